//! Every acceleration structure answers every ray exactly as linear search does: the same
//! object, the same `t` to the bit, the same tie rule (see `cardray::accel`). One binary,
//! one file per structure, sharing `support`.

mod support;

mod bvh;
mod grid;
mod kd;
