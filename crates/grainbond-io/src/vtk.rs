//! ParaView output in the VTK XML formats: unstructured grids ([`VtuFile`], `.vtu`) and time
//! series collections ([`PvdCollection`], `.pvd`).
//!
//! Files are ASCII (`format="ascii"`), so they can be inspected and diffed as text, and every
//! value is written in its shortest round-trip form. A typical DEM frame is two `.vtu` files
//! over the same particle centres: one with a vertex cell per particle and point data
//! (radius, velocity, group, broken-bond count), one with a line cell per bond and cell data
//! (normal force, shear force, damage); each goes into its own `.pvd` so ParaView shows two
//! time-aware sources.

mod pvd;
mod vtu;

pub use pvd::PvdCollection;
pub use vtu::{DataValues, VtuFile};
