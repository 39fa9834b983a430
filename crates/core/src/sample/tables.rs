//! A texture and the prefiltered tables its filter reads ([`Tables`]), in
//! RGB or, through `Working`, in linear light or U\*V\*W\*; and the
//! sealed interface of the filters that read them ([`Sampler`], whose
//! methods are the crate's own [`Kernel`]).

use super::Wrap;
use super::footprint::Footprint;
use super::mip::pyramid::{MipPyramid, halve};
use super::params::Order;
use super::repeated::table::RepeatedTable;
use super::sat::table::SumTable;
use crate::color_space::{FilterSpace, decode, encode};
use crate::texture::{Texture, pack, unpack};

/// A texture and the prefiltered tables its filters need; `prepare`
/// builds only the tables the scene's filter reads.
#[derive(Clone, Debug)]
pub struct Tables {
    pub(crate) texture: Texture,
    pub(crate) mips: Option<MipPyramid>,
    pub(crate) sat: Option<SumTable>,
    pub(crate) repeated: Vec<RepeatedTable>,
    pub(crate) wide: Option<Box<Working>>,
}

impl Tables {
    /// The texels.
    #[must_use]
    pub fn texture(&self) -> &Texture {
        &self.texture
    }

    /// Williams's pyramid, for `trilinear`, `ewa` and `ri2`–`ri4`, if built.
    #[must_use]
    pub fn mips(&self) -> Option<&MipPyramid> {
        self.mips.as_ref()
    }

    /// Crow's summed-area table, for `sat`, `sat-adaptive` and `auto`, if
    /// built.
    #[must_use]
    pub fn sat(&self) -> Option<&SumTable> {
        self.sat.as_ref()
    }

    /// Heckbert's n-fold integrated tables for `ri2`–`ri4`, one per wrap
    /// mode asked for.
    #[must_use]
    pub fn repeated(&self) -> &[RepeatedTable] {
        &self.repeated
    }

    /// In a space other than RGB, the tables of the working values' high
    /// and low bytes, which the filter reads (the tables above then hold
    /// the texture alone); `None` in RGB.
    #[must_use]
    pub fn working(&self) -> Option<[&Tables; 2]> {
        self.wide.as_ref().map(|w| [&w.high, &w.low])
    }

    /// `texture` with `mips` and the summed-area table if the filter
    /// `needs` it.
    pub(crate) fn with_mips(texture: Texture, needs: Needs, mips: Option<MipPyramid>) -> Self {
        let sat = needs.sat.then(|| SumTable::new(&texture));
        Self {
            texture,
            mips,
            sat,
            repeated: Vec::new(),
            wide: None,
        }
    }

    /// Heap bytes held by the texels and every table.
    #[must_use]
    pub fn heap_bytes(&self) -> u64 {
        self.texture.heap_bytes()
            + self.mips.as_ref().map_or(0, MipPyramid::heap_bytes)
            + self.sat.as_ref().map_or(0, SumTable::heap_bytes)
            + self
                .repeated
                .iter()
                .map(RepeatedTable::heap_bytes)
                .sum::<u64>()
            + self
                .wide
                .as_ref()
                .map_or(0, |w| w.high.heap_bytes() + w.low.heap_bytes())
    }

    /// The space the tables filter in.
    #[must_use]
    pub fn space(&self) -> FilterSpace {
        self.wide.as_ref().map_or(FilterSpace::Rgb, |w| w.space)
    }

    /// `sampler`'s colour over `fp`, filtered in the tables' space (see
    /// [`Tables::sample_batch`]).
    pub fn sample<S: Sampler>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        match &self.wide {
            None => Kernel::sample(sampler, self, wrap, fp),
            Some(wide) => wide.sample(sampler, wrap, fp),
        }
    }

    /// `sampler`'s value over `fp` before its final rounding, per channel
    /// in 8-bit units (0 to 255), for tables that filter in RGB; `None`
    /// for tables in another space, whose values are working values (see
    /// `Working`).
    #[must_use]
    pub fn mean<S: Sampler>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> Option<[f32; 3]> {
        self.wide
            .is_none()
            .then(|| Kernel::mean(sampler, self, wrap, fp))
    }

    /// `n` rounded up to a whole number of the groups `sampler`'s batch
    /// path takes at once (eight with AVX2 for most filters; filtering in
    /// another space goes one at a time), so that a batch padded to it
    /// leaves no remainder to the one-at-a-time path.
    #[must_use]
    pub fn padded_len<S: Sampler>(&self, sampler: &S, n: usize) -> usize {
        match &self.wide {
            None => n.next_multiple_of(Kernel::lanes(sampler, self)),
            Some(_) => n,
        }
    }

    /// `out[i]` = `sampler`'s colour over `fps[i]`, filtered in the
    /// tables' space.
    pub fn sample_batch<S: Sampler>(
        &self,
        sampler: &S,
        wrap: Wrap,
        fps: &[Footprint],
        out: &mut [[u8; 3]],
    ) {
        match &self.wide {
            None => Kernel::sample_batch(sampler, self, wrap, fps, out),
            Some(wide) => {
                for (o, fp) in out.iter_mut().zip(fps) {
                    *o = wide.sample(sampler, wrap, fp);
                }
            }
        }
    }
}

/// The tables a sampler reads besides the texels; `prepare` builds only
/// these.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Needs {
    /// Williams's pyramid.
    pub(crate) mips: bool,
    /// Crow's summed-area table.
    pub(crate) sat: bool,
    /// Heckbert's repeated-integration tables of this order (2–4), one per
    /// wrap mode.
    pub(crate) repeated: Option<Order>,
}

impl Needs {
    /// The mip pyramid alone.
    pub(crate) const MIPS: Self = Self {
        mips: true,
        sat: false,
        repeated: None,
    };
    /// The summed-area table alone.
    pub(crate) const SAT: Self = Self {
        mips: false,
        sat: true,
        repeated: None,
    };
}

/// A texture filter's kernel: what every sampler type implements.
pub(crate) trait Kernel: Sync {
    /// Whether the filter reads the derivatives; if not, the rasterizer
    /// does not compute them.
    const NEEDS_DERIVATIVES: bool;

    /// The filtered colour of `tex` over `fp`.
    fn sample(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3];

    /// The filtered value before its final rounding, per channel in texel
    /// units (0 to 255): what [`Kernel::sample`] rounds, except that the
    /// steps `sample` rounds on the way (trilinear's two levels,
    /// supersampling's sub-samples) stay unrounded here too. Filtering in
    /// another colour space averages working values through this.
    fn mean(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3];

    /// `out[i] = self.sample(tex, wrap, &fps[i])` for every i (up to the
    /// shorter length): filters with a vector path override this, with
    /// the same results.
    #[inline]
    fn sample_batch(&self, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        for (fp, o) in fps.iter().zip(out) {
            *o = self.sample(tex, wrap, fp);
        }
    }

    /// How many footprints [`Kernel::sample_batch`] takes at once: a batch
    /// whose length is a multiple of this runs wholly on the vector path
    /// (a caller pads its batch to one rather than leave a remainder to
    /// the one-at-a-time path). 1 for filters without one.
    #[inline]
    fn lanes(&self, tex: &Tables) -> usize {
        let _ = tex;
        1
    }

    /// The tables the filter reads besides the texels.
    fn needs(&self) -> Needs {
        Needs::default()
    }
}

/// A texture filter: one of the sampler types of [`crate::sample`]
/// ([`Point`](super::Point), [`Bilinear`](super::Bilinear),
/// [`Sat`](super::Sat), …), handed to [`Tables::sample`] or
/// [`Tables::sample_batch`], which filter in the tables' colour space.
/// Sealed: its methods belong to a crate-private trait (the bound below is
/// private on purpose), so the only way to sample is through [`Tables`],
/// which knows the colour space its values are in.
///
/// ```
/// use txtmp_core::sample::{Filter, Footprint, Sampler, Sat, Tables, Wrap};
/// use txtmp_core::texture::Texture;
/// fn through_tables<S: Sampler>(s: &S, t: &Tables, fp: &Footprint) -> [u8; 3] {
///     t.sample(s, Wrap::Repeat, fp)
/// }
/// let t = Tables::for_filter(Texture::checker(8, 2), Filter::SAT);
/// let fp = Footprint { s: 4.0, t: 4.0, d_dx: [8.0, 0.0], d_dy: [0.0, 8.0] };
/// assert!(through_tables(&Sat, &t, &fp).iter().all(|&v| v == 127 || v == 128));
/// ```
///
/// ```compile_fail
/// use txtmp_core::sample::{Footprint, Sampler, Tables, Wrap};
/// fn around_tables<S: Sampler>(s: &S, t: &Tables, fp: &Footprint) -> [u8; 3] {
///     s.sample(t, Wrap::Repeat, fp) // error: method `sample` is private
/// }
/// ```
#[allow(private_bounds)]
pub trait Sampler: Kernel {}

impl<T: Kernel> Sampler for T {}

/// The high- and low-byte tables of a texture's working values.
#[derive(Clone, Debug)]
pub(crate) struct Working {
    /// The space the working values are in.
    pub(crate) space: FilterSpace,
    /// High bytes of the working values, with their tables.
    pub(crate) high: Tables,
    /// Low bytes of the working values, with their tables.
    pub(crate) low: Tables,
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

impl Working {
    /// The working values of `texture` in `space`, with the tables a
    /// filter `needs`.
    pub(crate) fn new(texture: &Texture, needs: Needs, space: FilterSpace) -> Self {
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
            let sides = [base.width, base.height];
            (
                MipPyramid::from_levels(sides, high),
                MipPyramid::from_levels(sides, low),
            )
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
    pub(crate) fn sample<S: Kernel>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let hi = sampler.mean(&self.high, wrap, fp);
        let lo = sampler.mean(&self.low, wrap, fp);
        let c = decode(self.space, [0, 1, 2].map(|k| 256.0 * hi[k] + lo[k]));
        [0, 1, 2].map(|k| c[k].clamp(self.range[k][0], self.range[k][1]))
    }
}

#[cfg(test)]
mod tests {
    use super::Tables;
    use crate::color_space::FilterSpace;
    use crate::sample::testing::random_texture;
    use crate::sample::{Bilinear, Ewa, Filter, Point, Repeated, Sat, Trilinear, Wrap};

    /// A batch padded to `padded_len` runs whole on the vector path: a
    /// multiple of eight with AVX2 for the filters that have one (but
    /// EWA), and no padding for those without or when another colour
    /// space filters one at a time; and the padded batch's first colours
    /// are the unpadded batch's.
    #[test]
    fn avx2_padding_reaches_whole_vector_groups_only_where_there_are_some() {
        crate::sample::simd::require_avx2();
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let tex = random_texture(37, 29, &mut x);
        let rgb = |f: &str| Tables::for_filter(tex.clone(), Filter::parse(f).unwrap());
        let (tri, sat) = (rgb("trilinear"), rgb("sat"));
        for n in 1..=64usize {
            let up = n.next_multiple_of(8);
            assert_eq!(rgb("point").padded_len(&Point, n), up);
            assert_eq!(rgb("bilinear").padded_len(&Bilinear, n), up);
            assert_eq!(tri.padded_len(&Trilinear, n), up);
            assert_eq!(sat.padded_len(&Sat, n), up);
            // EWA's lanes cost their footprints' areas: a padded group
            // measured dearer than the remainder one at a time.
            assert_eq!(rgb("ewa").padded_len(&Ewa, n), n);
            assert_eq!(
                rgb("ri2").padded_len(&Repeated::new(crate::sample::Order(2)), n),
                n
            );
        }
        let linear = Tables::for_layers(
            tex.clone(),
            Filter::parse("trilinear").unwrap(),
            FilterSpace::Linear,
            &[Wrap::Repeat],
        );
        assert_eq!(linear.padded_len(&Trilinear, 5), 5);
        let fps: Vec<_> = (0..5)
            .map(|k| crate::sample::Footprint {
                s: 3.3 * k as f32,
                t: 1.7 * k as f32,
                d_dx: [2.5, 0.3],
                d_dy: [-0.4, 3.1],
            })
            .collect();
        let mut padded = fps.clone();
        padded.resize(tri.padded_len(&Trilinear, 5), fps[4]);
        let (mut a, mut b) = ([[0u8; 3]; 5], [[0u8; 3]; 8]);
        tri.sample_batch(&Trilinear, Wrap::Repeat, &fps, &mut a);
        tri.sample_batch(&Trilinear, Wrap::Repeat, &padded, &mut b);
        assert_eq!(a[..], b[..5]);
    }
}
