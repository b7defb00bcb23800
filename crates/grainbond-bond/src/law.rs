//! The bond law: forces and torques of an intact bond, and the step at which it breaks
//! (docs/model.md section 4).
//!
//! With `n` from `j` to `i`, `delta` the overlap and the relative velocities of
//! [`PairKinematics`]:
//!
//! ```text
//! f_n = k_n (delta_0 - delta) + gamma_n (v_c . n)        signed, positive in tension
//! f_s = -k_s xi_s - gamma_s v_t                          shear force on i
//! f_r = -k_r xi_r - gamma_r v_r                          bending quasi-force
//! f_o = -k_o xi_o - gamma_o v_o                          torsion quasi-force, along n
//! force on i   = -f_n n + f_s                            (on j: minus that)
//! torque on i  = -a'_i n x f_s + a_ij n x f_r + a_ij f_o
//! torque on j  = -a'_j n x f_s - a_ij n x f_r - a_ij f_o
//! M_r = a_ij n x f_r,   M_o = a_ij f_o
//! ```
//!
//! The springs are the contact crate's incremental [`SpringLaw`] without a Coulomb limit:
//! each step `xi` is rotated into the current geometry (the tangent plane for `xi_s`, `xi_r`;
//! the normal line for `xi_o`, so a held twist keeps its moment) and incremented by `v dt`.
//!
//! Each step: update the springs, form the loads, evaluate the criterion on the elastic parts
//! `f_n^el = k_n (delta_0 - delta)`, `|k_s xi_s|`, `a_ij |k_r xi_r|`, `a_ij |k_o xi_o|`, and
//! advance the damage `D` by the material's [`crate::damage`] law from them. The forces act
//! with `(1 - D)`. The bond breaks at this step where `D` reaches one (for the default brittle
//! bond: where `g >= 0`) and its force is not applied ([`BondOutcome::Broken`]); the caller
//! treats the pair as a frictional contact with fresh springs from then on.

use crate::criterion::{Criterion, FailureCriterion, FailureMode};
use crate::damage::DamageStep;
use crate::material::BondParameters;
use crate::state::BondState;
use crate::thresholds::Thresholds;
use grainbond_contact::{SpringAxis, SpringLaw};
use grainbond_geom::math::Real;
use grainbond_geom::number::{Number, Vec3};
use grainbond_geom::{PairGeometry, PairKinematics};
use serde::{Deserialize, Serialize};

/// The elastic (spring) loads of a bond, the input of the failure criteria (of four bonds,
/// with `N` the four-lane number).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BondLoads<N = Real> {
    /// Normal force `f_n^el = k_n (delta_0 - delta)` (N), positive in tension.
    pub normal: N,
    /// Shear force magnitude `|k_s xi_s|` (N).
    pub shear: N,
    /// Bending moment magnitude `a_ij |k_r xi_r|` (N m).
    pub bending: N,
    /// Torsion moment magnitude `a_ij |k_o xi_o|` (N m).
    pub torsion: N,
}

/// Forces, torques and loads of an intact bond at one step (of four bonds, with `N` the
/// four-lane number). The force on `j` is `-force_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondForces<N: Number = Real> {
    /// Total force on `i`, `-f_n n + f_s` (N).
    pub force_i: N::Vector,
    /// Torque on `i` (N m).
    pub torque_i: N::Vector,
    /// Torque on `j` (N m).
    pub torque_j: N::Vector,
    /// Normal force `f_n` with its damping (N), positive in tension.
    pub normal: N,
    /// Shear force `f_s` on `i` with its damping (N).
    pub shear: N::Vector,
    /// Bending moment `M_r = a_ij n x f_r` on `i` (N m).
    pub bending: N::Vector,
    /// Torsion moment `M_o = a_ij f_o` on `i` (N m).
    pub torsion: N::Vector,
    /// The elastic loads of the undamaged springs, which the criterion saw.
    pub elastic: BondLoads<N>,
    /// The yield function `g` of those loads (negative: inside the surface).
    pub g: N,
    /// The damage after the step (one or more: the bond broke).
    pub damage: N,
}

/// The loads at which a bond broke.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Breakage {
    /// The elastic loads at the breaking step.
    pub loads: BondLoads,
    /// The yield function `g` at the breaking step (`g >= 0` for a brittle bond; a damaged
    /// bond may break inside the surface).
    pub g: Real,
    /// The mode that contributed most to `g`.
    pub mode: FailureMode,
    /// The damage before the breaking step (zero for a brittle bond).
    pub damage: Real,
}

/// What one step of the bond law gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BondOutcome {
    /// The bond holds: apply these forces.
    Intact(BondForces),
    /// The bond broke at this step: apply no bond force; the pair is a frictional contact with
    /// fresh springs from now on.
    Broken(Breakage),
}

impl BondOutcome {
    /// The forces of an intact bond, `None` if it broke.
    pub fn forces(&self) -> Option<&BondForces> {
        match self {
            Self::Intact(forces) => Some(forces),
            Self::Broken(_) => None,
        }
    }

    /// The breakage, `None` if the bond holds.
    pub fn breakage(&self) -> Option<&Breakage> {
        match self {
            Self::Intact(_) => None,
            Self::Broken(breakage) => Some(breakage),
        }
    }
}

/// An unlimited incremental spring of the bond.
#[inline(always)]
fn spring<N: Number>(axis: SpringAxis, stiffness: N, damping: Real) -> SpringLaw<N> {
    SpringLaw { axis, stiffness, damping: stiffness.constant(damping), limit: None }
}

/// Advances the bond `state` of a pair of spheres by one step `dt` and returns its forces, or
/// the breakage if its criterion says `g >= 0` (see [`crate::law`] for the order).
pub fn bond_interaction(
    geometry: &PairGeometry,
    kinematics: &PairKinematics,
    params: &BondParameters,
    state: &mut BondState,
    dt: Real,
) -> BondOutcome {
    bond_interaction_over_step(geometry, kinematics, kinematics, params, state, dt)
}

/// [`bond_interaction`] for an integrator that tells apart the relative motion `drift` that
/// moved the pair during the step (it stretches the springs) and the relative velocity
/// `current` at the end of the step (it drives the dashpots), as
/// [`grainbond_contact::SpringLaw::update`] explains.
#[inline(always)]
pub fn bond_interaction_over_step(
    geometry: &PairGeometry,
    drift: &PairKinematics,
    current: &PairKinematics,
    params: &BondParameters,
    state: &mut BondState,
    dt: Real,
) -> BondOutcome {
    bond_outcome(geometry, (drift, current), params, state, dt, false)
}

/// [`bond_interaction_over_step`], the bond held intact whatever its yield function where
/// `hold`.
#[inline(always)]
pub(crate) fn bond_outcome(
    geometry: &PairGeometry,
    (drift, current): (&PairKinematics, &PairKinematics),
    params: &BondParameters,
    state: &mut BondState,
    dt: Real,
    hold: bool,
) -> BondOutcome {
    let before = state.damage;
    let mut forces = bond_step(geometry, drift, current, params, state, dt);
    if !params.damage.is_brittle() {
        damage_step(&mut forces, params, state, geometry, dt);
    }
    let broke = !hold && params.damage.breaks(forces.g, forces.damage);
    match breakage(broke, params.criterion, (forces.elastic, forces.g), before, &state.thresholds) {
        Some(breakage) => BondOutcome::Broken(breakage),
        None => BondOutcome::Intact(forces),
    }
}

/// The breakage of a bond that `broke` at a step that gave the elastic `loads` and the yield
/// function `g`, with the damage `before` it, against its `thresholds` under `criterion`;
/// `None` where it holds (the mode is found only for a bond that breaks).
#[inline(always)]
pub(crate) fn breakage(
    broke: bool,
    criterion: Criterion,
    (loads, g): (BondLoads, Real),
    before: Real,
    thresholds: &Thresholds,
) -> Option<Breakage> {
    broke.then(|| Breakage { loads, g, mode: criterion.evaluate(&loads, thresholds).mode, damage: before })
}

/// One step of the bond law with its verdict left to the caller
/// ([`crate::Damage::breaks`]), for one bond or four in the lanes: the undamaged forces as if
/// the bond held; a damage law then goes on with [`damage_step`].
#[inline(always)]
pub(crate) fn bond_step<N: Number>(
    geometry: &PairGeometry<N>,
    drift: &PairKinematics<N>,
    current: &PairKinematics<N>,
    params: &BondParameters<N>,
    state: &mut BondState<N>,
    dt: N,
) -> BondForces<N> {
    let n = &geometry.normal;
    let f_s = spring(SpringAxis::Tangent, params.k_s, params.gamma_s).update(
        &mut state.xi_s,
        n,
        &drift.tangential,
        &current.tangential,
        dt,
    );
    let f_r = spring(SpringAxis::Tangent, params.k_r, params.gamma_r).update(
        &mut state.xi_r,
        n,
        &drift.rolling,
        &current.rolling,
        dt,
    );
    let f_o = spring(SpringAxis::Normal, params.k_o, params.gamma_o).update(
        &mut state.xi_o,
        n,
        &drift.torsion,
        &current.torsion,
        dt,
    );
    let a_ij = geometry.reduced_radius;
    let elastic_normal = params.k_n * (state.delta_0 - geometry.overlap);
    let elastic = BondLoads {
        normal: elastic_normal,
        shear: params.k_s * state.xi_s.norm_squared().sqrt(),
        bending: a_ij * params.k_r * state.xi_r.norm_squared().sqrt(),
        torsion: a_ij * params.k_o * state.xi_o.norm_squared().sqrt(),
    };
    let g = params.criterion.yield_function(&elastic, &state.thresholds);
    let f_n = elastic_normal + current.normal_speed * params.gamma_n;
    let bending = n.cross(&f_r).scale(a_ij);
    let torsion = f_o.scale(a_ij);
    let shear_arm = n.cross(&f_s);
    BondForces {
        force_i: n.scale(-f_n) + f_s,
        torque_i: shear_arm.scale(-geometry.corrected_radius_i) + bending + torsion,
        torque_j: shear_arm.scale(-geometry.corrected_radius_j) - bending - torsion,
        normal: f_n,
        shear: f_s,
        bending,
        torsion,
        elastic,
        g,
        damage: state.damage,
    }
}

/// The step of a damage law after [`bond_step`]: advances the damage of `state` from what the
/// undamaged springs of the step in `geometry` said (`forces`) and scales its forces by `1 - D`.
#[inline(always)]
pub(crate) fn damage_step<N: Number>(
    forces: &mut BondForces<N>,
    params: &BondParameters<N>,
    state: &mut BondState<N>,
    geometry: &PairGeometry<N>,
    dt: N,
) {
    let step = DamageStep {
        damage: state.damage,
        g: forces.g,
        ratio: params.criterion.load_ratio_of(&forces.elastic, &state.thresholds),
        energy: spring_energy(geometry, params, state),
        reduced_radius: geometry.reduced_radius,
        dt,
    };
    state.damage = params.damage.evolve(&step);
    let intact = forces.g.constant(1.0) - state.damage;
    let f = forces;
    (f.force_i, f.torque_i, f.torque_j) = (f.force_i.scale(intact), f.torque_i.scale(intact), f.torque_j.scale(intact));
    (f.normal, f.shear, f.bending, f.torsion) =
        (f.normal * intact, f.shear.scale(intact), f.bending.scale(intact), f.torsion.scale(intact));
    f.damage = state.damage;
}

/// The elastic energy (J) of the bond's four springs undamaged:
/// `(k_n (delta_0 - delta)^2 + k_s |xi_s|^2 + k_r |xi_r|^2 + k_o |xi_o|^2) / 2`.
#[inline(always)]
fn spring_energy<N: Number>(geometry: &PairGeometry<N>, params: &BondParameters<N>, state: &BondState<N>) -> N {
    let stretch = state.delta_0 - geometry.overlap;
    (params.k_n * stretch * stretch
        + params.k_s * state.xi_s.norm_squared()
        + params.k_r * state.xi_r.norm_squared()
        + params.k_o * state.xi_o.norm_squared())
        * 0.5
}

/// Evaluates one step of the bond law on a copy of `state`, leaving the bond as it was (the
/// diagnostic of LAMMPS's bond `single()`); `dt = 0` reads the loads of the present springs.
pub fn bond_single(
    geometry: &PairGeometry,
    kinematics: &PairKinematics,
    params: &BondParameters,
    state: &BondState,
    dt: Real,
) -> BondOutcome {
    let mut copy = *state;
    bond_interaction(geometry, kinematics, params, &mut copy, dt)
}

/// The elastic energy (J) stored in the bond's four springs, of stiffness `(1 - D) k`:
/// `(1 - D) (k_n (delta_0 - delta)^2 + k_s |xi_s|^2 + k_r |xi_r|^2 + k_o |xi_o|^2) / 2`.
pub fn bond_energy(geometry: &PairGeometry, params: &BondParameters, state: &BondState) -> Real {
    (1.0 - state.damage) * spring_energy(geometry, params, state)
}
