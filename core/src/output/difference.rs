//! How far one picture is from another, channel by channel: the one comparison the golden
//! tests, the stability suite, `cardray chart` and `cardray analyze` all make.

use super::sink::Rgb8;

/// Histograms of the absolute differences between two pictures of the same size: per
/// channel, and per pixel (its largest channel difference). Every figure derives from them.
///
/// ```
/// use cardray::Rgb8;
/// use cardray::output::Difference;
/// let a = [Rgb8::new(10, 20, 30), Rgb8::new(0, 0, 0)];
/// let b = [Rgb8::new(10, 23, 30), Rgb8::new(0, 0, 1)];
/// let d = Difference::of(&a, &b).unwrap();
/// assert_eq!((d.max(), d.channels_off(), d.pixels_off_by_more_than(2)), (3, 2, 1));
/// assert_eq!(d.share_of_pixels_within(2), 0.5);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    channel: [u64; 256],
    pixel: [u64; 256],
}

impl Difference {
    /// Compares two pictures; `None` when their lengths differ.
    pub fn of(a: &[Rgb8], b: &[Rgb8]) -> Option<Self> {
        if a.len() != b.len() {
            return None;
        }
        let mut d = Self {
            channel: [0; 256],
            pixel: [0; 256],
        };
        for (p, q) in a.iter().zip(b) {
            d.add(*p, *q);
        }
        Some(d)
    }

    /// Compares two pictures given as RGB bytes (three a pixel); `None` when their lengths
    /// differ or are not a multiple of three.
    pub fn of_bytes(a: &[u8], b: &[u8]) -> Option<Self> {
        if !a.len().is_multiple_of(3) {
            return None;
        }
        let (a, _) = a.as_chunks::<3>();
        let (b, _) = b.as_chunks::<3>();
        let pixel = |c: &[u8; 3]| Rgb8::new(c[0], c[1], c[2]);
        let mut d = Self {
            channel: [0; 256],
            pixel: [0; 256],
        };
        if a.len() != b.len() {
            return None;
        }
        for (p, q) in a.iter().zip(b) {
            d.add(pixel(p), pixel(q));
        }
        Some(d)
    }

    fn add(&mut self, p: Rgb8, q: Rgb8) {
        let c = [p.r.abs_diff(q.r), p.g.abs_diff(q.g), p.b.abs_diff(q.b)];
        for &v in &c {
            self.channel[usize::from(v)] += 1;
        }
        self.pixel[usize::from(c[0].max(c[1]).max(c[2]))] += 1;
    }

    /// Pixels compared.
    pub fn pixels(&self) -> u64 {
        self.pixel.iter().sum()
    }

    /// The largest channel difference (0 for identical pictures).
    pub fn max(&self) -> u8 {
        self.channel.iter().rposition(|&n| n > 0).unwrap_or(0) as u8
    }

    /// Channels that differ at all.
    pub fn channels_off(&self) -> u64 {
        self.channel[1..].iter().sum()
    }

    /// Pixels with some channel more than `levels` off.
    pub fn pixels_off_by_more_than(&self, levels: u8) -> u64 {
        self.pixel[usize::from(levels) + 1..].iter().sum()
    }

    /// Share (0 to 1) of pixels whose every channel is at most `levels` off (1 for empty
    /// pictures).
    pub fn share_of_pixels_within(&self, levels: u8) -> f64 {
        let n = self.pixels();
        if n == 0 {
            return 1.0;
        }
        1.0 - self.pixels_off_by_more_than(levels) as f64 / n as f64
    }

    /// Share (0 to 1) of channels at most `levels` off (1 for empty pictures).
    pub fn share_of_channels_within(&self, levels: u8) -> f64 {
        let n: u64 = self.channel.iter().sum();
        if n == 0 {
            return 1.0;
        }
        self.channel[..=usize::from(levels)].iter().sum::<u64>() as f64 / n as f64
    }

    /// The mean absolute channel difference, in levels of 255.
    pub fn mean(&self) -> f64 {
        let n: u64 = self.channel.iter().sum();
        let sum: u64 = (0..256).map(|v| v as u64 * self.channel[v]).sum();
        sum as f64 / n.max(1) as f64
    }

    /// Peak signal-to-noise ratio in dB, `f64::INFINITY` for identical pictures.
    pub fn psnr_db(&self) -> f64 {
        let n: u64 = self.channel.iter().sum();
        let sum_sq: u64 = (0..256).map(|v| (v * v) as u64 * self.channel[v]).sum();
        if sum_sq == 0 {
            return f64::INFINITY;
        }
        let mse = sum_sq as f64 / n as f64;
        10.0 * libm::log10(255.0 * 255.0 / mse)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_and_known_differences() {
        let a = [Rgb8::new(1, 2, 3); 4];
        let same = Difference::of(&a, &a).unwrap();
        assert_eq!((same.max(), same.channels_off(), same.mean()), (0, 0, 0.0));
        assert_eq!(same.psnr_db(), f64::INFINITY);
        let mut b = a;
        b[0] = Rgb8::new(1, 2, 255);
        let d = Difference::of(&a, &b).unwrap();
        assert_eq!((d.max(), d.channels_off(), d.pixels()), (252, 1, 4));
        assert_eq!(d.share_of_pixels_within(251), 0.75);
        assert_eq!(d.share_of_channels_within(0), 11.0 / 12.0);
        assert_eq!(d.mean(), 21.0);
        // MSE = 252^2 / 12: PSNR = 10 log10(255^2 * 12 / 252^2).
        assert!((d.psnr_db() - 10.0 * libm::log10(65025.0 * 12.0 / 63504.0)).abs() < 1e-12);
        let bytes: [u8; 12] = [1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3];
        let mut other = bytes;
        other[2] = 255;
        assert_eq!(Difference::of_bytes(&bytes, &other), Some(d));
        assert_eq!(Difference::of(&a, &a[1..]), None);
        assert_eq!(Difference::of_bytes(&bytes, &bytes[1..]), None);
    }
}
