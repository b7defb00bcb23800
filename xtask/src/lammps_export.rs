//! The LAMMPS side of the cross-code check: the export of a grainbond world (one copy, in
//! `grainbond::export::lammps`, which `grainbond export --lammps` uses too) and the running of
//! LAMMPS on it.

mod run;

pub use grainbond::export::lammps::{BondCoefficients, Sample, export};
pub use run::{Lammps, Pull, Run};
