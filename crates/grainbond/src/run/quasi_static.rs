//! A quasi-static Load stage (docs/model.md section 5, Quasi-static loading): the group moves by
//! increments of travel, each followed by the equilibrium of the free particles
//! ([`World::quasi_static_increment`]); then, as long as some bond's yield function is not
//! negative, the one with the largest breaks and the rest find a new equilibrium at the same
//! travel (an avalanche, resolved one bond at a time). The force is recorded at every
//! equilibrium, the last one before a break included: the peak is met where the first bond of
//! an avalanche reaches its yield surface.
//!
//! Between two breaks each increment aims at the next bond to reach its surface: with every
//! bond's yield function `g` at the last two equilibria, `travel = min(-g / (dg/dtravel)) +
//! min_increment` over the bonds whose `g` rises, within `[min_increment, max_increment]`: where
//! `g` is linear in the travel the bond breaks at most `min_increment` past its yield point. The
//! first increment after the start or an avalanche, with no rate to go by, is `min_increment`.

use super::runner::Runner;
use super::{Progress, mismatched};
use crate::error::RunError;
use crate::world::{BondYield, Group, QuasiStaticSettings, WallDrive, World, WorldWall};
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_scene::{LoadEnd, LoadStage, QuasiStaticSpec};
use serde::{Deserialize, Serialize};

/// What a quasi-static stage carries from one increment to the next.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Increments {
    /// The travel so far (m) and that of the next increment (zero for the first: the
    /// equilibrium where the stage starts).
    at: Real,
    next: Real,
    /// The yield function of every intact bond at the last equilibrium that gives a rate, by
    /// pair of ids (increasing), and the travel there (m); empty at the start and after an
    /// avalanche.
    yields: Vec<((ParticleId, ParticleId), Real)>,
    yields_at: Real,
    /// Increments taken, Newton iterations, bonds broken, loose particles held.
    pub(super) taken: u64,
    pub(super) iterations: u64,
    pub(super) broken: u64,
    pub(super) held_loose: u64,
}

impl Increments {
    /// The travel of the next increment from the yield functions `now` (module docs), and
    /// keeps them for the one after.
    fn plan(&mut self, now: &[BondYield], spec: &QuasiStaticSpec) {
        let step = self.at - self.yields_at;
        let mut to_yield = Real::INFINITY;
        if self.yields.is_empty() || step <= 0.0 {
            to_yield = spec.min_increment;
        } else {
            for bond in now {
                let Ok(k) = self.yields.binary_search_by(|(ids, _)| ids.cmp(&bond.ids)) else { continue };
                let rate = (bond.g - self.yields[k].1) / step;
                if rate > 0.0 {
                    to_yield = to_yield.min(-bond.g / rate);
                }
            }
        }
        self.next = (to_yield + spec.min_increment).clamp(spec.min_increment, spec.max_increment);
        self.yields = now.iter().map(|b| (b.ids, b.g)).collect();
        self.yields.sort_by_key(|&(ids, _)| ids);
        self.yields_at = self.at;
    }

    /// After an avalanche: the next increment is the smallest, and the rates start again.
    fn restart(&mut self, spec: &QuasiStaticSpec) {
        self.next = spec.min_increment;
        self.yields.clear();
        self.yields_at = self.at;
    }

    /// A summary for the stage's report.
    pub(super) fn note(&self) -> String {
        format!(
            "quasi-static: {} equilibria in {} Newton iterations, {} bonds broken one at a time, {} loose particles held",
            self.taken, self.iterations, self.broken, self.held_loose
        )
    }
}

/// The pull of a Load stage as its caller has read it.
pub(super) struct Pull<'a> {
    /// The driven group, its direction and its speed (m/s), the clock of a quasi-static stage.
    pub(super) group: &'a Group,
    pub(super) direction: Vector,
    pub(super) speed: Real,
    /// The failure's fraction of the peak, where the stage ends on failure.
    pub(super) drop_fraction: Option<Real>,
}

impl Runner<'_> {
    /// Runs (or continues) the quasi-static Load stage `load` with its `pull`.
    pub(super) fn load_quasi_static(
        &mut self,
        world: &mut World,
        load: &LoadStage,
        spec: &QuasiStaticSpec,
        pull: &Pull,
        name: &str,
    ) -> Result<(), RunError> {
        let speed = pull.speed;
        let file = self.scene.source().to_string();
        let failed = |reason: String| RunError::Stage { file: file.clone(), stage: name.into(), reason };
        let moving = |w: &&WorldWall| w.velocity != Vector::zeros() || !matches!(w.drive, WallDrive::Constant);
        if let Some(wall) = world.walls.iter().find(moving) {
            return Err(failed(format!("the wall `{}` moves: a quasi-static stage holds every wall still", wall.name)));
        }
        if world.bonds.as_ref().is_some_and(|b| !b.material.damage.is_brittle()) {
            return Err(failed(
                "the bonds carry a damage law, whose time a quasi-static stage does not have: use `method: Explicit`"
                    .into(),
            ));
        }
        let settings = QuasiStaticSettings {
            tolerance: spec.tolerance,
            length: spec.max_increment,
            max_iterations: spec.max_iterations,
        };
        // No ringing to wait out: the failure is confirmed by travel alone.
        let until = match load.until.clone() {
            LoadEnd::Failure { drop_fraction, confirm_displacement, max_displacement, parting, .. } => {
                LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time: 0.0, max_displacement, parting }
            }
            other => other,
        };
        let solve = |world: &mut World, travel: Real, increments: &mut Increments| {
            let done = world
                .quasi_static_increment(travel / speed, &settings)
                .map_err(|e| failed(format!("at a travel of {:.6e} m: {e}", increments.at + travel)))?;
            increments.at += travel;
            increments.iterations += done.iterations as u64;
            increments.held_loose += done.held_loose as u64;
            Ok::<_, RunError>(())
        };
        loop {
            let increments = self.increments(name)?;
            solve(world, increments.next, increments)?;
            increments.taken += 1;
            let mut broke = false;
            loop {
                self.equilibrium_reached(world, pull, name)?;
                let yields = world.bond_yields();
                let most_loaded =
                    yields.iter().filter(|y| y.g >= 0.0).max_by(|a, b| a.g.total_cmp(&b.g).then(b.ids.cmp(&a.ids)));
                let increments = self.increments(name)?;
                match most_loaded {
                    Some(bond) if world.break_bond(bond.index) => {
                        increments.broken += 1;
                        broke = true;
                        solve(world, 0.0, increments)?;
                    }
                    _ if broke => break increments.restart(spec),
                    _ => break increments.plan(&yields, spec),
                }
            }
            let Progress::Load { start, origin, curve, .. } = &self.state.progress else {
                return Err(mismatched(self.scene, name));
            };
            let displacement = (world.group_displacement(pull.group) - *origin).dot(&pull.direction);
            if curve.finished(&until, displacement, world.time - *start) {
                return Ok(());
            }
            self.between_increments(world)?;
        }
    }

    /// The quasi-static progress of the stage in progress.
    fn increments(&mut self, name: &str) -> Result<&mut Increments, RunError> {
        match &mut self.state.progress {
            Progress::Load { increments, .. } => Ok(increments),
            _ => Err(mismatched(self.scene, name)),
        }
    }

    /// At an equilibrium: the curve's point, the records and the snapshots.
    fn equilibrium_reached(&mut self, world: &World, pull: &Pull, name: &str) -> Result<(), RunError> {
        let Progress::Load { start, origin, curve, .. } = &mut self.state.progress else {
            return Err(mismatched(self.scene, name));
        };
        let (group, direction) = (pull.group, pull.direction);
        let displacement = (world.group_displacement(group) - *origin).dot(&direction);
        curve.push(displacement, world.time - *start, world.group_force(group).dot(&direction), pull.drop_fraction);
        self.recorder.sample(world, true)?;
        if self.snapshot_is_due(world) {
            self.write_snapshot(world)?;
        }
        self.progress.update(world.time, world.step);
        Ok(())
    }

    /// Between two increments (where a run resumed from a checkpoint goes on the same way):
    /// the checkpoints and the stop requests, as after a step of the dynamics.
    fn between_increments(&mut self, world: &World) -> Result<(), RunError> {
        let stop = self.stop_reason();
        let timed = self.checkpoint_is_timed();
        self.checkpoint_and_stop(world, stop, timed)
    }
}
