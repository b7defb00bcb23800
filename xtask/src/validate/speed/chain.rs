//! The methods of `speed/methods.rs` on the smallest bonded sample with a closed-form answer: a
//! vertical chain of three 4 mm glass beads under gravity, the bottom one held, the top one the
//! grip pulled up. The upper bond carries the grip's pull less the grip's weight, so it breaks
//! when the grip pulls `C_n + m g`: the peak force of every quasi-static pull.

use super::super::Context;
use super::super::result::{Part, Table, Test};
use crate::Result;
use grainbond::run_scene;
use grainbond_scene::{ChainSpec, LoadMethod, MassScalingSpec, QuasiStaticSpec, Scene};
use serde_json::json;

/// The chain pulled at `rate` (m/s) by `method`, the pull under local damping `local`.
fn chain(rate: f64, method: LoadMethod, local: f64) -> Scene {
    ChainSpec { pull_velocity: rate, method, pull_damping: local, ..ChainSpec::default() }.scene()
}

pub fn run(_ctx: &Context) -> Result<Part> {
    let spec = ChainSpec::default();
    let (expected, dt) = (spec.quasi_static_peak(), spec.time_step);
    // (method, setting, scene, whether it is a quasi-static answer: a pull no faster in inertia
    // than 1e-3 m/s, or the quasi-static solver).
    let mut settings: Vec<(&str, String, Scene, bool)> = Vec::new();
    for rate in [1e-4, 1e-3, 1e-2, 1e-1] {
        settings.push(("explicit", format!("{rate:e} m/s"), chain(rate, LoadMethod::Explicit, 0.0), rate <= 1e-3));
    }
    for rate in [1e-2, 1e-1] {
        let scene = chain(rate, LoadMethod::Explicit, 0.7);
        settings.push(("local damping", format!("{rate:e} m/s, alpha 0.7"), scene, false));
    }
    for factor in [1e2_f64, 1e4] {
        let scaling = MassScalingSpec::to_time_step(dt * factor.sqrt());
        let scene = chain(1e-4, LoadMethod::MassScaled(scaling), 0.0);
        settings.push(("mass scaling", format!("1e-4 m/s, masses x {factor:e}"), scene, factor <= 1e2));
    }
    for increment in [1e-7, 1e-8] {
        let method = LoadMethod::QuasiStatic(QuasiStaticSpec::with_increments(increment, 1e-10));
        let setting = format!("increments <= {:.2} um", increment * 1e6);
        settings.push(("quasi-static", setting, chain(1e-3, method, 0.0), true));
    }
    let mut table = Table::new(
        format!("The bonded chain's peak force by method, against C_n + m g = {expected:.6} N"),
        &["method", "setting", "peak (N)", "error", "steps", "wall time (ms)"],
    );
    let mut tests = Vec::new();
    let mut data = Vec::new();
    for (family, setting, scene, quasi_static) in &settings {
        let outcome = run_scene(scene, None)?;
        let peak = outcome.summary.traction.first().ok_or("the chain has no load result")?.peak_force_n;
        let error = peak / expected - 1.0;
        let wall = outcome.summary.wall_time_s;
        table.row(vec![
            family.to_string(),
            setting.clone(),
            format!("{peak:.6}"),
            format!("{:+.3} %", 100.0 * error),
            format!("{}", outcome.summary.steps),
            format!("{:.1}", wall * 1e3),
        ]);
        data.push(json!({"method": family, "setting": setting, "peak_n": peak, "error": error,
            "steps": outcome.summary.steps, "wall_s": wall}));
        if *quasi_static {
            tests.push(Test::relative(
                format!("chain's peak force, {family}, {setting}"),
                "C_n + m g: the upper bond breaks under the grip's pull less its weight",
                expected,
                peak,
                "N",
                0.01,
            ));
        }
    }
    Ok(Part {
        summary: format!(
            "the chain's peak force meets C_n + m g = {expected:.4} N within 1 % at 1e-3 m/s and slower, with the \
             masses scaled by 100 at 1e-4 m/s, and quasi-statically"
        ),
        method: format!(
            "A vertical chain of three 4 mm glass beads (Table 1's bond, C = {} N), the bottom one held, the top \
             one pulled up, under gravity: the upper bond breaks when the grip pulls C_n + m g = {expected:.6} N. \
             Pulled explicitly at four rates, under local damping 0.7, with its masses scaled at 1e-4 m/s \
             (the time step times the square root of the factor) and quasi-statically; each ends 1 um after the \
             force last stood above a tenth of its peak's rise. Judged at 1 %: the pulls whose inertia is that \
             of 1e-3 m/s or slower, and the quasi-static ones; the others are reported.",
            spec.strength
        ),
        tests,
        tables: vec![table],
        figures: Vec::new(),
        notes: Vec::new(),
        data: json!(data),
    })
}
