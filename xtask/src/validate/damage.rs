//! `damage`: the hourglass with bonds that degrade between intact and broken (docs/model.md
//! section 4, Damage).
//!
//! 1. **Softening** (`damage/softening.rs`): sigma_M, the peak and the post-peak against the
//!    fracture energy `G_f` in units of `E_0`, the elastic energy of a 4 mm bond at its tensile
//!    strength; `G_f = 0` must give the brittle bond's `series.csv` and `broken_bonds.csv` byte
//!    for byte, and sigma_M must not fall as `G_f` rises.
//! 2. **Creep** (`damage/creep.rs`): the delayed-failure curve, the sample held by the `Hold`
//!    servo at fractions of the brittle pull's peak force until it fails; the time to failure
//!    must fall as the fraction rises, and a hold below the creep threshold must not fail.
//!
//! Every pull starts from the settled packing of its pour seed that the other hourglass checks
//! share (`hourglass::packing`) and runs in `target/validate/runs/damage/<label>/`, whose
//! `series.csv` and `broken_bonds.csv` the check reads (`damage/outputs.rs`).

mod creep;
mod hold;
mod outputs;
mod pull;
mod runner;
mod softening;

use super::Context;
use super::result::Findings;
pub(super) use super::result::Part;
use crate::Result;
use std::path::PathBuf;

/// The folder `hourglass::pull` runs `label` in.
fn run_dir(ctx: &Context, label: &str) -> PathBuf {
    ctx.out.join("runs").join(ctx.check_name()).join(label)
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let parts = [("softening", softening::run(ctx)?), ("creep", creep::run(ctx)?)];
    Ok(Findings::of_parts("Damaging bonds in the hourglass: softening and creep", parts))
}
