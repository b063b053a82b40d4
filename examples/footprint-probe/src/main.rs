//! A bare-metal program whose code is the lecture renderer (`whitted::Renderer<f32>`) and
//! nothing else, for measuring flash per primitive feature.
//!
//! The world it renders is hidden behind [`core::hint::black_box`], so the optimiser cannot
//! see which primitives occur and keeps the code of every primitive compiled into the core:
//! exactly the situation of firmware whose scene is data. The difference between builds
//! with all of the core's `shape-*` features and with only some is the flash those
//! primitives cost. It is linked without a runtime or a vector table (the entry point is
//! `_start`); it is measured, never run.
#![no_std]
#![no_main]

use core::hint::black_box;

use cardray::shapes::{Plane, Shape, Sphere};
use cardray::{whitted, Rgb8, ScanlineSink, Vec3};

static MATERIALS: [whitted::Material<f32>; 1] = [whitted::Material::matte(Vec3::new(0.8, 0.8, 0.8))];
static OBJECTS: [whitted::Object<'static, f32>; 2] = [
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 1.0), 1.0)), 0),
    whitted::Object::new(Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))), 0),
];
static LIGHTS: [whitted::Light<f32>; 1] = [whitted::Light::Point {
    position: Vec3::new(3.0, -3.0, 6.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];
static WORLD: whitted::World<'static, f32> = whitted::World::new(
    &OBJECTS,
    &MATERIALS,
    &LIGHTS,
    whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::new(0.0, -6.0, 2.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
        40.0,
    )),
    Vec3::new(0.1, 0.1, 0.1),
    Vec3::new(0.0, 0.0, 0.0),
);

/// Rows go nowhere (but the optimiser cannot know that).
struct Discard;

impl ScanlineSink for Discard {
    type Error = ();
    fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> Result<(), ()> {
        black_box(row);
        Ok(())
    }
}

/// The entry point the linker looks for.
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let world: &whitted::World<'static, f32> = black_box(&WORLD);
    let settings = black_box(whitted::Settings::new(32, 32));
    if let Ok(renderer) = whitted::Renderer::new(world, &settings) {
        let mut row = [Rgb8::new(0, 0, 0); 32];
        let _ = black_box(renderer.render(&mut row, &mut Discard));
    }
    loop {
        core::hint::spin_loop();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
