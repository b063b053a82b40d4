//! Bounding volumes: a box, a sphere or a cylinder around each object, tested first.

use cardray::accel::BoundingKind;

use cardray::accel::AccelKind;

use crate::support::{assert_bounding_exact, same_picture};

#[test]
fn bounding_volumes_keep_the_picture() {
    for kind in BoundingKind::ALL {
        same_picture(AccelKind::None, Some(kind));
    }
    same_picture(AccelKind::Bvh, Some(BoundingKind::Cylinder));
}

#[test]
fn bounding_volumes_change_no_answer_and_save_tests() {
    for kind in BoundingKind::ALL {
        let (saved, made) = assert_bounding_exact(kind);
        // Random rays through a cube of objects miss most of them.
        assert!(
            saved * 2 > made,
            "{}: {saved} of {made} tests saved",
            kind.name()
        );
    }
}
