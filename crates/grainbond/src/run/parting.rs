//! The parting of a failed sample (docs/model.md section 6, The residual force): once a Load
//! stage has confirmed the failure, its group accelerates to the parting speed and is pulled on
//! by the dynamics until no chain of intact bonds joins it to a held particle. The residual is
//! then the weight the bonds hang on the group, the force the grip would carry at rest: a
//! number the pull's rate and method do not move, where the force just after the failure
//! still holds the load of the last bonds across the crack.

use super::runner::Runner;
use super::{Progress, mismatched};
use crate::error::RunError;
use crate::world::{Group, World};
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Motion;
use grainbond_scene::{LoadEnd, LoadStage, Parting};
use serde::{Deserialize, Serialize};

/// Where a Load stage's parting began.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct PartingStart {
    /// The world's time then (s).
    time: Real,
    /// The pull's speed before it (m/s), the group's again at the stage's end.
    pub(super) pull_speed: Real,
}

impl PartingStart {
    /// The group's speed (m/s) at `time`: up from the pull's at the parting's acceleration, to
    /// its speed.
    fn speed(&self, parting: &Parting, time: Real) -> Real {
        (self.pull_speed + parting.acceleration * (time - self.time)).min(parting.speed)
    }
}

impl Runner<'_> {
    /// Parts the failed sample of Load stage `load` (module docs), its group driven along
    /// `direction` at `pull_speed` so far; returns the weight the bonds hang on the group once
    /// parted, none if the parting's travel ran out first. The group is driven at `pull_speed`
    /// again at the end.
    pub(super) fn part(
        &mut self,
        world: &mut World,
        load: &LoadStage,
        group: &Group,
        direction: &Vector,
        pull_speed: Real,
        name: &str,
    ) -> Result<Option<Real>, RunError> {
        let LoadEnd::Failure { parting: Some(parting), .. } = load.until else {
            return Ok(None);
        };
        let Progress::Load { curve, parting: began, .. } = &mut self.state.progress else {
            return Err(mismatched(self.scene, name));
        };
        if began.is_none() {
            curve.begin_parting();
            *began = Some(PartingStart { time: world.time, pull_speed });
        }
        // The parting can only happen where a bond broke: the parts are found again then.
        let intact = |world: &World| world.bonds.as_ref().map_or(0, |b| b.store.intact());
        let (mut intact_when_judged, mut driven_at) = (None, None);
        let weight = loop {
            let Progress::Load { start, origin, curve, parting: Some(began), .. } = &mut self.state.progress else {
                return Err(mismatched(self.scene, name));
            };
            let displacement = (world.group_displacement(group) - *origin).dot(direction);
            curve.push(displacement, world.time - *start, world.group_force(group).dot(direction), None);
            let intact_now = Some(intact(world));
            if intact_when_judged != intact_now {
                intact_when_judged = intact_now;
                if let Some(weight) = world.hanging_weight(group) {
                    break Some(weight);
                }
            }
            if displacement - curve.parting_from().unwrap_or(displacement) >= parting.max_travel {
                break None;
            }
            let speed = began.speed(&parting, world.time);
            if driven_at != Some(speed) {
                world.set_motion(&group.members, Motion::Driven(speed * direction));
                driven_at = Some(speed);
            }
            self.step(world)?;
        };
        world.set_motion(&group.members, Motion::Driven(pull_speed * direction));
        Ok(weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parting_speed_rises_at_its_acceleration_to_its_speed() {
        let parting = Parting { speed: 0.1, acceleration: 9.81, max_travel: 5e-3 };
        let start = PartingStart { time: 1.0, pull_speed: 1e-3 };
        assert_eq!(start.speed(&parting, 1.0), 1e-3);
        assert!((start.speed(&parting, 1.005) - (1e-3 + 9.81 * 0.005)).abs() < 1e-12);
        // 0.099 m/s more takes 10.1 ms at one g.
        assert_eq!(start.speed(&parting, 1.0101), 0.1);
        assert_eq!(start.speed(&parting, 2.0), 0.1);
    }
}
