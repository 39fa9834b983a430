//! The methods of a filter, behind the sealed [`super::Sampler`]: the
//! crate calls them; users sample through [`super::Tables`], which knows
//! the colour space the values are in.

use super::filter::Needs;
use super::{Footprint, Tables, Wrap};

/// A texture filter's kernel: what every sampler type implements.
pub trait Kernel: Sync {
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

    /// The tables the filter reads besides the texels.
    fn needs(&self) -> Needs {
        Needs::default()
    }
}
