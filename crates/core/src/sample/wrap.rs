//! What happens to texture coordinates outside [0, 1] ([`Wrap`]), and the
//! index rules every filter uses: floors that saturate, and wrapping.

use crate::named::named_enum;

named_enum! {
    /// What happens to texture coordinates outside [0, 1].
    Wrap {
        /// Tile.
        Repeat = "repeat",
        /// Hold the edge texel.
        Clamp = "clamp",
        /// Tile, mirroring every other copy.
        Mirror = "mirror",
    }
}

/// Maps a texel index into `0..n` by the wrap mode.
#[inline]
#[must_use]
pub fn wrap_index(i: i32, n: u32, wrap: Wrap) -> u32 {
    // Inside the texture every mode is the identity: no division.
    if (i as u32) < n {
        return i as u32;
    }
    let n = n as i32;
    let k = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as u32
}

/// The wrapped indices of texel `i` and its right (or upper) neighbour
/// `i + 1`, with at most one division.
#[inline]
#[must_use]
pub fn wrap_pair(i: i32, n: u32, wrap: Wrap) -> (u32, u32) {
    if (i as u32) < n.saturating_sub(1) {
        return (i as u32, i as u32 + 1);
    }
    match wrap {
        Wrap::Repeat => {
            let a = if n.is_power_of_two() {
                (i as u32) & (n - 1)
            } else {
                i.rem_euclid(n as i32) as u32
            };
            (a, if a + 1 == n { 0 } else { a + 1 })
        }
        Wrap::Clamp | Wrap::Mirror => (
            wrap_index(i, n, wrap),
            wrap_index(i.saturating_add(1), n, wrap),
        ),
    }
}

/// A texel coordinate as an index, saturating for huge or non-finite
/// values (NaN goes to 0), so that wrapping is always defined.
#[inline]
pub(crate) fn floor_index(x: f32) -> i32 {
    floor_clamped(x, INDEX_LIMIT)
}

/// Largest |index| [`floor_index`] gives: far from i32 overflow in the +1
/// of bilinear and the 2n of mirror.
pub(crate) const INDEX_LIMIT: f32 = (1 << 28) as f32;

/// floor(x) clamped to ±`limit` (under 2³¹), NaN going to 0.
#[inline]
pub(crate) fn floor_clamped(x: f32, limit: f32) -> i32 {
    // `as` truncates, saturates and maps NaN to 0; one step down for
    // negative non-integers makes it floor, without a libm call (x86-64's
    // baseline has no rounding instruction).
    let x = x.clamp(-limit, limit);
    let i = x as i32;
    i - i32::from((i as f32) > x)
}
