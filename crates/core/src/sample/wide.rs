//! Filtering in linear light or U\*V\*W\* (see [`crate::color_space`]).
//!
//! The texture's working values (16 bits a channel) are held as two 8-bit
//! textures, their high and low bytes, each with the tables the filter
//! needs; the pyramid is built from the 16-bit values and then split.
//! Every filter is linear in the texel values, so 256·mean(high) +
//! mean(low), from the filters' unrounded means ([`Kernel::mean`]), is
//! the filtered working value. It goes back to 8-bit sRGB, clamped to the
//! texture's range channel by channel (an average in U\*V\*W\* may leave
//! it; one in linear light cannot).

use super::mip::{MipPyramid, halve};
use super::{FilterSpace, Needs, Wrap};
use super::{Footprint, Kernel, Tables};
use crate::color_space::{decode, encode};
use crate::texture::{Texture, pack, unpack};

/// The high- and low-byte tables of a texture's working values.
#[derive(Clone, Debug)]
pub struct Wide {
    /// The space the working values are in.
    pub space: FilterSpace,
    /// High bytes of the working values, with their tables.
    pub high: Tables,
    /// Low bytes of the working values, with their tables.
    pub low: Tables,
    /// Least and greatest value of each channel of the texture.
    range: [[u8; 2]; 3],
}

/// 16-bit working texels, rows bottom first.
struct Work {
    width: u32,
    height: u32,
    texels: Vec<[u16; 3]>,
}

impl Work {
    fn at(&self, i: u32, k: u32) -> [u32; 3] {
        self.texels[(k * self.width + i) as usize].map(u32::from)
    }

    fn half(&self) -> Self {
        let (width, height, texels) = halve(
            self.width,
            self.height,
            |i, k| self.at(i, k),
            |c| c.map(|v| v as u16),
        );
        Self {
            width,
            height,
            texels,
        }
    }

    /// The high- and low-byte textures.
    fn split(&self) -> (Texture, Texture) {
        let bytes = |shift: u32| {
            let words = self
                .texels
                .iter()
                .map(|c| pack(c.map(|v| (v >> shift) as u8)))
                .collect();
            Texture::from_words(self.width, self.height, words)
        };
        (bytes(8), bytes(0))
    }
}

impl Wide {
    /// The working values of `texture` in `space`, with the tables a
    /// filter `needs`.
    pub(super) fn new(texture: &Texture, needs: Needs, space: FilterSpace) -> Self {
        let base = Work {
            width: texture.width(),
            height: texture.height(),
            texels: texture
                .words()
                .iter()
                .map(|&w| encode(space, unpack(w)))
                .collect(),
        };
        let mips = needs.mips.then(|| {
            let (mut high, mut low) = (Vec::new(), Vec::new());
            let mut last: Option<Work> = None;
            loop {
                let from = last.as_ref().unwrap_or(&base);
                if from.width == 1 && from.height == 1 {
                    break;
                }
                let next = from.half();
                let (h, l) = next.split();
                high.push(h);
                low.push(l);
                last = Some(next);
            }
            (MipPyramid::from_levels(high), MipPyramid::from_levels(low))
        });
        let (high_mips, low_mips) = mips.unzip();
        let (high, low) = base.split();
        let mut range = [[255, 0]; 3];
        for &w in texture.words() {
            for (r, v) in range.iter_mut().zip(unpack(w)) {
                *r = [r[0].min(v), r[1].max(v)];
            }
        }
        Self {
            space,
            high: Tables::with_mips(high, needs, high_mips),
            low: Tables::with_mips(low, needs, low_mips),
            range,
        }
    }

    /// `sampler`'s colour over `fp`, filtered in the working space.
    #[inline]
    pub fn sample<S: Kernel>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let hi = sampler.mean(&self.high, wrap, fp);
        let lo = sampler.mean(&self.low, wrap, fp);
        let c = decode(self.space, [0, 1, 2].map(|k| 256.0 * hi[k] + lo[k]));
        [0, 1, 2].map(|k| c[k].clamp(self.range[k][0], self.range[k][1]))
    }
}
