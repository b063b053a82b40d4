//! The bounding volume hierarchy.

use cardray::accel::AccelKind;

use crate::support::{assert_contract, assert_exact, assert_exact_special, assert_same_picture};

#[test]
fn bvh_answers_every_ray_as_linear_search() {
    let rays = assert_exact(AccelKind::Bvh);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn bvh_keeps_the_picture() {
    assert_same_picture(AccelKind::Bvh);
}

#[test]
fn bvh_visits_every_box_the_ray_meets() {
    let rays = assert_contract(AccelKind::Bvh);
    assert!(rays > 2000, "{rays} rays checked");
}

#[test]
fn bvh_is_exact_in_awkward_worlds() {
    let rays = assert_exact_special(AccelKind::Bvh);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn bvh_offers_few_primitives() {
    let (all, culled) = crate::support::offers_per_ray(AccelKind::Bvh);
    eprintln!("bvh: {all:.1} offers a ray, {culled:.1} culling");
    assert!(all < 20.0 && culled < all, "{all} {culled} of 300");
}
