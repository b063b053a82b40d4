//! Every acceleration structure answers every ray exactly as linear search does: the same
//! object, the same `t` to the bit, the same tie rule (see `cardray::accel`). One binary,
//! one file per structure, sharing `support`.

mod support;

mod bih;
mod bounding;
mod bsp;
mod bvh;
mod grid;
mod kd;

/// The checks each structure's file does not make itself, for every structure: the
/// traversal contract on bare boxes, awkward worlds, and the edge cases.
mod every {
    use cardray::accel::AccelKind;

    use crate::support::{assert_contract, assert_edge_cases, assert_exact_special};

    #[test]
    fn bsp_and_bih_visit_every_box_the_ray_meets_and_are_exact_in_awkward_worlds() {
        for kind in [AccelKind::Bsp, AccelKind::Bih] {
            assert!(assert_contract(kind) > 2000, "{}", kind.name());
            assert!(assert_exact_special(kind) > 2000, "{}", kind.name());
        }
    }

    #[test]
    fn bvh_grid_and_kd_pass_the_edge_cases() {
        for kind in [AccelKind::Bvh, AccelKind::Grid, AccelKind::Kd] {
            assert_edge_cases(kind);
        }
    }
}
