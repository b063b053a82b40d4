//! One name for a target property the minray tracer's layout depends on (`src/minray/
//! tracer.rs`): `soft_float`, where `f32` is computed in software, that is Arm without the
//! hard-float ABI (Cortex-M0, M3) and RISC-V without the F extension (RV32IMAC).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(soft_float)");
    let var = |name: &str| std::env::var(name).unwrap_or_default();
    let (arch, abi, features) = (
        var("CARGO_CFG_TARGET_ARCH"),
        var("CARGO_CFG_TARGET_ABI"),
        var("CARGO_CFG_TARGET_FEATURE"),
    );
    let has_f = features.split(',').any(|f| f == "f");
    if (arch == "arm" && abi != "eabihf") || (arch == "riscv32" && !has_f) {
        println!("cargo::rustc-cfg=soft_float");
    }
}
