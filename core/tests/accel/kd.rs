//! The kd-tree.

use cardray::accel::AccelKind;

use crate::support::{assert_contract, assert_exact, assert_exact_special, assert_same_picture};

#[test]
fn kd_answers_every_ray_as_linear_search() {
    let rays = assert_exact(AccelKind::Kd);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn kd_keeps_the_picture() {
    assert_same_picture(AccelKind::Kd);
}

#[test]
fn kd_visits_every_box_the_ray_meets() {
    let rays = assert_contract(AccelKind::Kd);
    assert!(rays > 2000, "{rays} rays checked");
}

#[test]
fn kd_is_exact_in_awkward_worlds() {
    let rays = assert_exact_special(AccelKind::Kd);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn kd_offers_few_primitives() {
    let (all, culled) = crate::support::offers_per_ray(AccelKind::Kd);
    eprintln!("kd: {all:.1} offers a ray, {culled:.1} culling");
    assert!(all < 20.0 && culled < all, "{all} {culled} of 300");
}
