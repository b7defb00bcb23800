//! `speed-accuracy`: what an answer costs.
//!
//! 1. **Steps** (`speed/steps.rs`): the hourglass at one fast rate with the time step at
//!    fractions of the critical step and several neighbour skins.
//! 2. **Methods** (`speed/methods.rs`): the frontier of the quasi-static methods on the
//!    hourglass, three pour seeds: explicit pulls from 1e-1 to 1e-5 m/s, local damping, mass
//!    scaling and the implicit quasi-static solver, each sigma_M's error against the explicit
//!    1e-5 m/s pull and its wall time, and where each method fails.
//! 3. **Chain** (`speed/chain.rs`): the same methods on the bonded chain, against the analytic
//!    peak force `C_n + m g`.

mod chain;
mod methods;
mod steps;

use super::Context;
use super::result::Findings;
use crate::Result;

pub fn run(ctx: &Context) -> Result<Findings> {
    let parts = [("steps", steps::run(ctx)?), ("methods", methods::run(ctx)?), ("chain", chain::run(ctx)?)];
    Ok(Findings::of_parts("Speed against accuracy: time steps, skins and quasi-static methods", parts))
}
