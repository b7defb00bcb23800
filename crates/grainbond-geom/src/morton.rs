//! Z-order (Morton) space-filling curve ordering.

use crate::bounds::{bounding_box, frame_scale};
use nalgebra::Vector3;

/// Bits of cell coordinate per axis; three of them fill 63 bits of a `u64`.
const BITS: u32 = 21;

/// Permutation of the particle indices along a Z-order (Morton) curve.
///
/// The bounding box of the particles is cut into cubic cells of edge `cell`,
/// counted from its lower corner. Each particle gets the Morton code of its
/// cell, the bits of the cell coordinates interleaved as `… z1 y1 x1 z0 y0
/// x0` (`x` in the lowest bit), and the result lists the particle indices by
/// increasing code, ties broken by index, so it is fully deterministic.
/// `order[k]` is the particle to put in slot `k`.
///
/// Particles close in space end up close in the order, so storing them in
/// this order makes neighbour search and force loops cache friendly. A cell
/// of about one particle diameter is a good choice. If the box is more than
/// `2^21` cells long, the cell is enlarged to fit in 21 bits per axis.
///
/// A position with a NaN or infinite coordinate gets the cell the float to
/// integer cast gives it (the last for NaN and `+inf`, the first for `-inf`);
/// positions spread over more than `f64::MAX` are ordered in a halved frame.
///
/// # Panics
/// If `cell` is not positive and finite or there are more than `u32::MAX`
/// particles.
pub fn morton_order(positions: &[Vector3<f64>], cell: f64) -> Vec<u32> {
    assert!(cell.is_finite() && cell > 0.0, "cell must be positive and finite");
    assert!(u32::try_from(positions.len()).is_ok(), "particle indices must fit in u32");
    if positions.is_empty() {
        return Vec::new();
    }
    // Without a finite position any corner will do: every code is then the last.
    let (lo, hi) = bounding_box(positions).unwrap_or((Vector3::zeros(), Vector3::zeros()));
    let scale = frame_scale(&lo, &hi);
    let lo = lo * scale;
    let max_coord = ((1u64 << BITS) - 1) as f64;
    let inv = 1.0 / (cell * scale).max((hi * scale - lo).max() / max_coord);
    let mut keyed: Vec<(u64, u32)> = positions
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let code = (0..3).fold(0, |code, k| {
                let c = ((x[k] * scale - lo[k]) * inv).min(max_coord) as u64;
                code | (spread_bits(c) << k)
            });
            (code, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Moves bit `b` of a 21-bit value to bit `3 b`.
fn spread_bits(v: u64) -> u64 {
    let mut v = v & 0x1f_ffff;
    v = (v | v << 32) & 0x1f_0000_0000_ffff;
    v = (v | v << 16) & 0x1f_0000_ff00_00ff;
    v = (v | v << 8) & 0x100f_00f0_0f00_f00f;
    v = (v | v << 4) & 0x10c3_0c30_c30c_30c3;
    v = (v | v << 2) & 0x1249_2492_4924_9249;
    v
}

#[cfg(test)]
mod tests {
    use super::spread_bits;

    #[test]
    fn spread_bits_matches_bit_by_bit_interleave() {
        let naive = |v: u64| (0..21).fold(0, |acc, b| acc | ((v >> b) & 1) << (3 * b));
        for v in [0, 1, 2, 3, 0b1011_0110, 0x0f_f00f, 0x15_5555, 0x1f_ffff] {
            assert_eq!(spread_bits(v), naive(v), "{v:#x}");
        }
    }
}
