//! [`Collector`]: the observer of both tracers that builds the ray tree as the events come.
//!
//! Events are nested as the rays are (`cardray::observe`): a ray's start pushes it on a
//! stack, its end pops it and hands it to the term that asked for it; shadow rays end with
//! their answer. Of a pixel's camera samples, the tree of the chosen one is kept and the
//! colour of every one.

use std::cell::RefCell;

use cardray::observe::{RayKind, minray as m, whitted as w};
use cardray::{Real, Vec3};

use super::tree::{Hit, LightSample, LightShare, Nearest, Phong, Ray, Roots, Term, Test, V3};

/// Builds the tree of sample `chosen` of one pixel; see the module's note.
#[derive(Debug)]
pub(crate) struct Collector {
    state: RefCell<State>,
}

#[derive(Debug, Default)]
struct State {
    /// The render's depth: a ray with `level` levels left is at depth `depth - level`.
    depth: u32,
    chosen: u32,
    sample: u32,
    stack: Vec<Ray>,
    /// The secondary ray that just ended, for the term that follows.
    ended: Option<Ray>,
    tree: Option<Ray>,
    samples: Vec<V3>,
}

/// What a [`Collector`] gathered.
#[derive(Debug)]
pub(crate) struct Collected {
    /// The chosen sample's tree, if the pixel has that sample.
    pub tree: Option<Ray>,
    /// Every sample's colour, in order.
    pub samples: Vec<V3>,
}

fn v<R: Real>(v: Vec3<R>) -> V3 {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

impl Collector {
    /// A collector for a render of `depth` levels, keeping the tree of sample `chosen`.
    pub(crate) fn new(depth: u32, chosen: u32) -> Self {
        Self {
            state: RefCell::new(State {
                depth,
                chosen,
                ..State::default()
            }),
        }
    }

    pub(crate) fn finish(self) -> Collected {
        let state = self.state.into_inner();
        Collected {
            tree: state.tree,
            samples: state.samples,
        }
    }

    fn with<T>(&self, f: impl FnOnce(&mut State) -> T) -> T {
        f(&mut self.state.borrow_mut())
    }

    /// The ray being traced (events outside a ray are dropped).
    fn top(&self, f: impl FnOnce(&mut Ray)) {
        self.with(|s| {
            if let Some(ray) = s.stack.last_mut() {
                f(ray);
            }
        });
    }

    fn start(&self, kind: RayKind, level: u32, origin: V3, dir: V3) {
        self.with(|s| {
            let depth = match (kind, s.stack.last()) {
                (RayKind::Shadow, Some(parent)) => parent.depth,
                _ => s.depth.saturating_sub(level),
            };
            s.stack.push(Ray {
                kind: kind.name(),
                depth,
                origin,
                dir,
                ..Ray::default()
            });
        });
    }

    fn end(&self, colour: V3) {
        self.with(|s| {
            let Some(mut ray) = s.stack.pop() else {
                return;
            };
            ray.colour = Some(colour);
            if s.stack.is_empty() {
                s.samples.push(colour);
                if s.sample == s.chosen {
                    s.tree = Some(ray);
                }
            } else {
                s.ended = Some(ray);
            }
        });
    }

    /// A shadow ray ended; it goes to the last light sample of the ray below it.
    fn end_shadow(&self, blocker: Option<usize>, lit: bool) {
        self.with(|s| {
            let Some(shadow) = s.stack.pop() else {
                return;
            };
            let sample = s
                .stack
                .last_mut()
                .and_then(|ray| ray.lights.last_mut())
                .and_then(|light| light.samples.last_mut());
            if let Some(sample) = sample {
                sample.blocker = blocker;
                sample.lit = lit;
                sample.shadow = Some(shadow);
            }
        });
    }

    fn term(&self, name: &'static str, weight: f64, value: V3, secondary: bool) {
        self.with(|s| {
            let ray = if secondary { s.ended.take() } else { None };
            if let Some(top) = s.stack.last_mut() {
                top.terms.push(Term {
                    name,
                    weight,
                    value,
                    ray: ray.map(Box::new),
                });
            }
        });
    }

    fn test(&self, test: Test) {
        self.top(|ray| ray.tests.push(test));
    }

    fn nearest(&self, hit: Option<(usize, f64)>) {
        self.top(|ray| ray.nearest = hit.map(|(object, t)| Nearest { object, t }));
    }
}

impl<R: Real> m::Observer<R> for Collector {
    fn ray(&self, kind: RayKind, level: u32, origin: Vec3<R>, dir: Vec3<R>) {
        self.start(kind, level, v(origin), v(dir));
    }

    fn tested(&self, index: usize, test: &m::SphereTest<R>) {
        let result = match (test.nearest, test.roots.real, test.accepted) {
            (true, true, _) => "nearest",
            (true, false, _) => "sky",
            (false, false, _) => "miss",
            (false, true, true) => "farther",
            (false, true, false) => "behind",
        };
        self.test(Test {
            object: index,
            result,
            t: Some(test.root.to_f64()),
            roots: Some(Roots {
                near: test.roots.near.to_f64(),
                far: test.roots.far.to_f64(),
                real: test.roots.real,
                near_taken: test.near_taken,
                accepted: test.accepted,
            }),
        });
    }

    fn nearest(&self, hit: Option<(usize, R)>) {
        Collector::nearest(self, hit.map(|(i, t)| (i, t.to_f64())));
    }

    fn missed(&self, ambient: Vec3<R>) {
        self.top(|ray| ray.missed = Some(v(ambient)));
    }

    fn glow(&self, _index: usize, glow: Vec3<R>) {
        self.top(|ray| ray.glow = Some(v(glow)));
    }

    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, cos: R, eta: R) {
        self.top(|ray| {
            ray.hit = Some(Hit {
                point: v(point),
                normal: v(normal),
                flipped,
                cos: Some(cos.to_f64()),
                eta: Some(eta.to_f64()),
                material: None,
            });
        });
    }

    fn light(&self, index: usize, e: R) {
        let e = e.to_f64();
        self.top(|ray| {
            ray.lights.push(LightShare {
                light: index,
                e: Some(e),
                samples: Vec::new(),
                received: [0.0; 3],
            });
        });
    }

    fn shadow(&self, index: usize, seen: bool, share: Vec3<R>) {
        // The shadow ray (started after `light`) is on the stack: it becomes the sample.
        self.with(|s| {
            let Some(shadow) = s.stack.pop() else {
                return;
            };
            let blocker = if seen {
                None
            } else {
                shadow.nearest.map(|n| n.object).filter(|&o| o != index)
            };
            if let Some(light) = s.stack.last_mut().and_then(|ray| ray.lights.last_mut()) {
                light.received = v(share);
                light.samples.push(LightSample {
                    dir: shadow.dir,
                    dist: None,
                    facing: true,
                    shadow: Some(shadow),
                    blocker,
                    lit: seen,
                    phong: None,
                });
            }
        });
    }

    fn lights(&self, sum: Vec3<R>) {
        self.top(|ray| ray.light_sum = Some(v(sum)));
    }

    fn term(&self, term: m::Term, weight: R, value: Vec3<R>) {
        let secondary = matches!(term, m::Term::Reflected | m::Term::Refracted);
        Collector::term(self, term.name(), weight.to_f64(), v(value), secondary);
    }

    fn out_of_depth(&self) {
        self.top(|ray| ray.out_of_depth = true);
    }

    fn total_internal_reflection(&self, _e: R) {
        self.top(|ray| ray.total_internal_reflection = true);
    }

    fn ray_end(&self, colour: Vec3<R>) {
        self.end(v(colour));
    }
}

impl<R: Real> w::Observer<R> for Collector {
    fn sample(&self, k: u32) {
        self.with(|s| s.sample = k);
    }

    fn ray(&self, kind: RayKind, depth: u32, ray: &cardray::Ray<R>) {
        self.start(kind, depth, v(ray.origin), v(ray.dir));
    }

    fn tested(&self, index: usize, test: w::Test<R>) {
        let (result, t) = match test {
            w::Test::Culled => ("culled", None),
            w::Test::Miss => ("miss", None),
            w::Test::Hit(t) => ("nearest", Some(t.to_f64())),
        };
        self.test(Test {
            object: index,
            result,
            t,
            roots: None,
        });
    }

    fn nearest(&self, hit: Option<(usize, R)>) {
        Collector::nearest(self, hit.map(|(i, t)| (i, t.to_f64())));
    }

    fn missed(&self, background: Vec3<R>) {
        self.top(|ray| ray.missed = Some(v(background)));
    }

    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, material: usize) {
        self.top(|ray| {
            ray.hit = Some(Hit {
                point: v(point),
                normal: v(normal),
                flipped,
                cos: None,
                eta: None,
                material: Some(material),
            });
        });
    }

    fn ambient(&self, term: Vec3<R>) {
        self.top(|ray| ray.ambient = Some(v(term)));
    }

    fn light(&self, index: usize) {
        self.top(|ray| {
            ray.lights.push(LightShare {
                light: index,
                e: None,
                samples: Vec::new(),
                received: [0.0; 3],
            });
        });
    }

    fn light_sample(&self, dir: Vec3<R>, dist: R, facing: bool) {
        let dist = dist.to_f64();
        self.top(|ray| {
            if let Some(light) = ray.lights.last_mut() {
                light.samples.push(LightSample {
                    dir: v(dir),
                    dist: Some(dist),
                    facing,
                    ..LightSample::default()
                });
            }
        });
    }

    fn shadow(&self, blocker: Option<usize>) {
        self.end_shadow(blocker, blocker.is_none());
    }

    fn phong(&self, terms: &w::Phong<R>) {
        let phong = Phong {
            n_dot_l: terms.n_dot_l.to_f64(),
            r_dot_e: terms.r_dot_e.to_f64(),
            diffuse: v(terms.diffuse),
            highlight: terms.highlight.to_f64(),
        };
        self.top(|ray| {
            let sample = ray
                .lights
                .last_mut()
                .and_then(|light| light.samples.last_mut());
            if let Some(sample) = sample {
                sample.phong = Some(phong);
            }
        });
    }

    fn light_end(&self, index: usize, received: Vec3<R>) {
        self.top(|ray| {
            if let Some(light) = ray.lights.last_mut().filter(|l| l.light == index) {
                light.received = v(received);
            }
        });
    }

    fn term(&self, term: w::Term, weight: R, value: Vec3<R>) {
        Collector::term(self, term.name(), weight.to_f64(), v(value), true);
    }

    fn out_of_depth(&self) {
        self.top(|ray| ray.out_of_depth = true);
    }

    fn total_internal_reflection(&self) {
        self.top(|ray| ray.total_internal_reflection = true);
    }

    fn ray_end(&self, colour: Vec3<R>) {
        self.end(v(colour));
    }
}
