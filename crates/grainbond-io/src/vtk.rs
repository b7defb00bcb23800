//! ParaView output in the VTK XML formats: unstructured grids ([`VtuFile`], `.vtu`) and time
//! series collections ([`PvdCollection`], `.pvd`).
//!
//! A `.vtu` file holds its arrays as raw little-endian bytes in base64 appended data
//! ([`VtkEncoding::Base64`], the default: exact, compact, quick to write), or as text
//! ([`VtkEncoding::Ascii`]) to inspect and diff, every value then in its shortest round-trip
//! form. A typical DEM frame is two `.vtu` files over the same particle centres: one with a
//! vertex cell per particle and point data (radius, velocity, group, broken-bond count), one
//! with a line cell per bond and cell data (normal force, shear force, damage); each goes into
//! its own `.pvd` so ParaView shows two time-aware sources. Surfaces (walls) are triangle cells.

mod base64;
mod data;
mod pvd;
mod vtu;

pub use data::DataValues;
pub use pvd::PvdCollection;
pub use vtu::{VtkEncoding, VtuFile};
