//! `lab`: the laboratory tests of the walls (docs/model.md section 6, "Servo walls", "Stress
//! and strain", "Compression tests").
//!
//! 1. **Lattice** (`lab/lattice.rs`): a bonded simple-cubic lattice between platens: Young's
//!    modulus against `k_n^b/s`, the servo platen against its target, the Love-Weber stress
//!    against the platen's force over its area.
//! 2. **Loading rate** (`lab/rate.rs`): the UCS of `data/scenes/ucs.ron` at four platen speeds.
//! 3. **Triaxial** (`lab/triaxial.rs`): `data/scenes/triaxial.ron` at three confinements: the
//!    side walls' servos against `sigma_3`, and the Mohr-Coulomb friction angle and cohesion.
//! 4. **Love-Weber on a random packing** (`lab/love_weber.rs`): the UCS sample compressed on its
//!    initial branch: the Love-Weber stress of the whole sample against the platen's force.
//!
//! Every run is kept in `target/validate/runs/lab/<label>/` and reused for the same engine state
//! and scene (`lab/runner.rs`); the samples of the rate and triaxial parts are prepared once.

mod lattice;
mod love_weber;
mod mohr;
mod rate;
mod runner;
mod triaxial;

use super::Context;
use super::result::Findings;
pub(super) use super::result::Part;
use crate::Result;

pub fn run(ctx: &Context) -> Result<Findings> {
    let parts = [
        ("lattice", lattice::run(ctx)?),
        ("rate", rate::run(ctx)?),
        ("triaxial", triaxial::run(ctx)?),
        ("love-weber", love_weber::run(ctx)?),
    ];
    Ok(Findings::of_parts("Laboratory tests: a bonded lattice, UCS against the loading rate, triaxial envelope", parts))
}
