//! What a run reports: the stages, the bonds, the summary and the finished outcome.

use super::{CompressionResult, HoldResult};
use crate::record::Recorder;
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_bond::BrokenCounts;
use grainbond_geom::math::Real;
use serde::{Deserialize, Serialize};

/// How one stage went.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StageReport {
    /// `stages[k] (Kind)`.
    pub stage: String,
    /// Simulated time at its end (s).
    pub end_time_s: Real,
    /// Steps it took.
    pub steps: u64,
    /// What it did or found.
    pub note: String,
}

/// Bond counts of the run.
#[derive(Clone, Debug, Serialize)]
pub struct BondSummary {
    /// Bonds created by the `Bond` stage.
    pub created: usize,
    /// Bonds intact at the end.
    pub intact: usize,
    /// Bonds broken, by the mode that dominated `g`.
    pub broken: BrokenCounts,
}

/// What `summary.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The scene's name.
    pub scene: String,
    /// Number of particles.
    pub particles: usize,
    /// Time step (s).
    pub time_step_s: Real,
    /// Critical time step estimate at the start of the run (s), the same after a resume.
    pub critical_time_step_s: Real,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub simulated_time_s: Real,
    /// The step a resumed run continued from; `None` for a run from its start.
    pub resumed_from_step: Option<u64>,
    /// Steps taken by this invocation: `steps` less `resumed_from_step`.
    pub steps_timed: u64,
    /// Wall-clock time of this invocation's stepping (s): of the resumed part only after a resume.
    pub wall_time_s: Real,
    /// Particles times `steps_timed` per wall-clock second.
    pub particle_steps_per_second: Real,
    /// Kinetic energy of the free particles at the end (J).
    pub final_kinetic_energy_j: Real,
    /// One report per stage run.
    pub stages: Vec<StageReport>,
    /// Bond counts, once cohesion was activated.
    pub bonds: Option<BondSummary>,
    /// The result of each load stage.
    pub traction: Vec<TractionResult>,
    /// The result of each hold stage (left out where there is none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holds: Vec<HoldResult>,
    /// The result of each compression stage (left out where there is none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compression: Vec<CompressionResult>,
    /// Free particles held because they left the scene's domain.
    pub particles_lost: usize,
    /// Things the user should know (a settle stage that hit its time limit, ...).
    pub warnings: Vec<String>,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
}

impl std::fmt::Display for Summary {
    /// The lines the command line prints after a run: steps and throughput, each load stage's
    /// result, the bonds, the warnings.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let timed = match self.resumed_from_step {
            Some(from) => format!(" ({} resumed from step {from})", self.steps_timed),
            None => String::new(),
        };
        writeln!(
            f,
            "{} particles, {} steps{timed} of {:.3e} s ({:.4e} s simulated) in {:.2} s: {:.3e} particle-steps/s",
            self.particles,
            self.steps,
            self.time_step_s,
            self.simulated_time_s,
            self.wall_time_s,
            self.particle_steps_per_second
        )?;
        for t in &self.traction {
            writeln!(
                f,
                "traction of `{}` ({}): peak {:.4} N at {:.3e} m, residual {:.4} N, F_M {:.4} N{}",
                t.group,
                t.method,
                t.peak_force_n,
                t.displacement_at_peak_m,
                t.residual_force_n,
                t.strength_force_n,
                t.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
            )?;
        }
        for h in &self.holds {
            writeln!(f, "hold of `{}`: {}", h.group, h.outcome())?;
        }
        for c in &self.compression {
            writeln!(f, "compression by `{}`: {}", c.wall, c.outcome())?;
        }
        if let Some(b) = &self.bonds {
            writeln!(f, "bonds: {} created, {} intact, broken {:?}", b.created, b.intact, b.broken)?;
        }
        for w in &self.warnings {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}

/// A finished run: its summary, recorded series, load curves and final state.
#[derive(Debug)]
pub struct RunOutcome {
    /// The summary.
    pub summary: Summary,
    /// The recorded time series.
    pub recorder: Recorder,
    /// The force-displacement curve of each load stage.
    pub curves: Vec<LoadCurve>,
    /// The final state.
    pub world: World,
}
