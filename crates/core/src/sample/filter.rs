//! The filter concept in one place: which filter ([`Filter`], its payloads
//! typed), its names in scenes and flags, the tables a filter needs
//! ([`Tables::for_filter`]) and the one dispatch from a filter to its
//! sampler type ([`Filter::with_sampler`]).

use std::fmt;

use super::Wrap;
use super::mip::pyramid::MipPyramid;
use super::params::{Level, MAX_SUPERSAMPLES, Order, Samples};
use super::repeated::table::RepeatedTable;
use super::sat::table::SumTable;
use super::tables::{Needs, Sampler, Tables, Working};
use super::{Auto, Bilinear, Ewa, Jitter, Point, Repeated, Sat, SatAdaptive, Super, Trilinear};
use crate::color_space::FilterSpace;
use crate::texture::Texture;

/// The texture filter (thesis §5), as named in scenes and `--filter`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Filter {
    /// Nearest texel.
    Point,
    /// Bilinear interpolation of the four nearest texels.
    Bilinear,
    /// Williams's mipmap pyramid, trilinear.
    Trilinear,
    /// Repeated integration of order 1–4 (Heckbert); order 1 is Crow's
    /// summed-area table, `sat`.
    RepeatedIntegration(Order),
    /// Glassner's adaptive summed-area table.
    SatAdaptive,
    /// Elliptical weighted average (Greene & Heckbert).
    Ewa,
    /// N×N regular supersampling.
    Super(Samples),
    /// N×N stratified (jittered) supersampling, seeded.
    Jitter(Samples),
    /// A filter per pixel from the footprint, at a quality level
    /// (`auto:Q` or the scene's `quality` = Q, level = round(4·Q); see
    /// `sample/auto.rs`).
    Auto(Level),
}

impl Filter {
    /// Crow's summed-area table: repeated integration of order 1.
    pub const SAT: Self = Self::RepeatedIntegration(Order::SAT);

    /// `auto` at its default quality, 0.5 (level 2): the filter of a
    /// scene that names none, and what `"auto"` alone means.
    pub const AUTO: Self = Self::Auto(Level(2));

    /// The filter names a scene accepts (`N` stands for 1–16).
    pub const NAMES: &'static [&'static str] = &[
        "point",
        "bilinear",
        "trilinear",
        "sat",
        "sat-adaptive",
        "ri1",
        "ri2",
        "ri3",
        "ri4",
        "ewa",
        "super:N",
        "jitter:N",
        "auto",
        "auto:Q",
    ];

    /// One filter of each kind, from cheap to dear (supersampling at 4×4):
    /// what the quality harness and the reference images compare.
    pub const EACH_KIND: &'static [&'static str] = &[
        "point",
        "bilinear",
        "trilinear",
        "sat",
        "sat-adaptive",
        "ri2",
        "ri3",
        "ri4",
        "ewa",
        "super:4",
        "jitter:4",
    ];

    /// Parses a filter name.
    ///
    /// # Errors
    /// A message naming the accepted filters.
    pub fn parse(text: &str) -> Result<Self, String> {
        let samples = |n: &str| {
            n.parse::<u8>()
                .ok()
                .and_then(Samples::new)
                .ok_or_else(|| format!("\"{text}\": N must be from 1 to {MAX_SUPERSAMPLES}"))
        };
        Ok(match text {
            "point" => Self::Point,
            "bilinear" => Self::Bilinear,
            "trilinear" => Self::Trilinear,
            "sat" | "ri1" => Self::SAT,
            "ri2" => Self::RepeatedIntegration(Order(2)),
            "ri3" => Self::RepeatedIntegration(Order(3)),
            "ri4" => Self::RepeatedIntegration(Order(4)),
            "sat-adaptive" => Self::SatAdaptive,
            "ewa" => Self::Ewa,
            "auto" => Self::AUTO,
            _ => {
                if let Some(n) = text.strip_prefix("super:") {
                    Self::Super(samples(n)?)
                } else if let Some(n) = text.strip_prefix("jitter:") {
                    Self::Jitter(samples(n)?)
                } else if let Some(q) = text.strip_prefix("auto:") {
                    let q = q.parse::<f64>().ok().filter(|q| (0.0..=1.0).contains(q));
                    Self::Auto(Level::of_quality(q.ok_or_else(|| {
                        format!("\"{text}\": Q must be a quality from 0 to 1")
                    })?))
                } else {
                    return Err(format!(
                        "unknown filter \"{text}\"; expected one of: {}",
                        Self::NAMES.join(", ")
                    ));
                }
            }
        })
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Point => f.write_str("point"),
            Self::Bilinear => f.write_str("bilinear"),
            Self::Trilinear => f.write_str("trilinear"),
            Self::RepeatedIntegration(Order::SAT) => f.write_str("sat"),
            Self::RepeatedIntegration(n) => write!(f, "ri{}", n.get()),
            Self::SatAdaptive => f.write_str("sat-adaptive"),
            Self::Ewa => f.write_str("ewa"),
            Self::Super(n) => write!(f, "super:{}", n.get()),
            Self::Jitter(n) => write!(f, "jitter:{}", n.get()),
            Self::Auto(level) => write!(f, "auto:{}", level.quality()),
        }
    }
}

/// What to do with a filter's sampler, whatever its type: the argument of
/// [`Filter::with_sampler`] (a generic closure, which Rust lacks).
pub(crate) trait WithSampler {
    /// What it gives.
    type Output;
    /// Does it with `sampler`.
    fn with<S: Sampler>(self, sampler: S) -> Self::Output;
}

impl Filter {
    /// `job.with(sampler)` for this filter's sampler: the one place a
    /// filter becomes its sampler type. `auto` at levels 0 and 1–2 is
    /// bilinear and `sat` (see `sample/auto.rs`), so those levels run
    /// them directly.
    pub(crate) fn with_sampler<J: WithSampler>(self, job: J) -> J::Output {
        match self {
            Self::Point => job.with(Point),
            Self::Bilinear | Self::Auto(Level(0)) => job.with(Bilinear),
            Self::Trilinear => job.with(Trilinear),
            Self::RepeatedIntegration(Order::SAT) | Self::Auto(Level(1 | 2)) => job.with(Sat),
            Self::RepeatedIntegration(order) => job.with(Repeated::new(order)),
            Self::SatAdaptive => job.with(SatAdaptive),
            Self::Ewa => job.with(Ewa),
            Self::Super(n) => job.with(Super::new(n)),
            Self::Jitter(n) => job.with(Jitter::new(n)),
            Self::Auto(level) => job.with(Auto::new(level)),
        }
    }

    /// The tables this filter's sampler reads.
    pub(crate) fn needs(self) -> Needs {
        struct Of;
        impl WithSampler for Of {
            type Output = Needs;
            fn with<S: Sampler>(self, sampler: S) -> Needs {
                sampler.needs()
            }
        }
        self.with_sampler(Of)
    }

    /// Whether this filter reads each pixel's footprint (its sampler's
    /// `NEEDS_DERIVATIVES`): what a glossy environment widens and a solid
    /// texture's frequency clamp reads. `point` and `bilinear` do not.
    #[must_use]
    pub fn reads_footprint(self) -> bool {
        struct Of;
        impl WithSampler for Of {
            type Output = bool;
            fn with<S: Sampler>(self, _sampler: S) -> bool {
                S::NEEDS_DERIVATIVES
            }
        }
        self.with_sampler(Of)
    }
}

impl Tables {
    /// The texture with the tables `filter` needs, for layers that wrap
    /// by repeat, filtering in RGB.
    #[must_use]
    pub fn for_filter(texture: Texture, filter: Filter) -> Self {
        Self::for_layers(texture, filter, FilterSpace::Rgb, &[Wrap::Repeat])
    }

    /// The texture with the tables `filter` needs in `space` for layers
    /// wrapping by each of `wraps` (only repeated integration depends on
    /// the mode).
    #[must_use]
    pub fn for_layers(
        texture: Texture,
        filter: Filter,
        space: FilterSpace,
        wraps: &[Wrap],
    ) -> Self {
        let needs = filter.needs();
        let mut tables = if space == FilterSpace::Rgb {
            let mips = needs.mips.then(|| MipPyramid::new(&texture));
            Self::with_mips(texture, needs, mips)
        } else {
            let wide = Working::new(&texture, needs, space);
            let mut tables = Self::with_mips(texture, Needs::default(), None);
            tables.wide = Some(Box::new(wide));
            tables
        };
        for &w in wraps {
            tables.add_wrap(filter, w);
        }
        tables
    }

    /// Heap bytes that [`Tables::for_layers`] takes at its peak for a
    /// `width × height` texture with `filter` in `space` and `wraps`
    /// distinct wrap modes, computed without building anything: what
    /// `prepare` weighs against the memory budget.
    #[must_use]
    pub fn estimate_bytes(
        width: u32,
        height: u32,
        filter: Filter,
        space: FilterSpace,
        wraps: usize,
    ) -> u64 {
        let needs = filter.needs();
        let texels = 4 * u64::from(width) * u64::from(height);
        let rgb = texels
            + if needs.mips || needs.repeated.is_some() {
                MipPyramid::bytes_for(width, height)
            } else {
                0
            }
            + if needs.sat {
                SumTable::bytes_for(width, height)
            } else {
                0
            }
            + needs.repeated.map_or(0, |o| {
                wraps as u64 * RepeatedTable::bytes_for(width, height, u32::from(o.get().max(2)))
            });
        if space == FilterSpace::Rgb {
            rgb
        } else {
            // The texture, its high- and low-byte tables, and the 16-bit
            // working texels of two levels while the pyramid is made.
            texels + 2 * rgb + 3 * texels
        }
    }

    /// Adds what `filter` needs for a layer wrapping by `wrap`, if missing:
    /// the repeated-integration table padded for that mode.
    pub fn add_wrap(&mut self, filter: Filter, wrap: Wrap) {
        if let Some(wide) = &mut self.wide {
            wide.high.add_wrap(filter, wrap);
            wide.low.add_wrap(filter, wrap);
            return;
        }
        let Some(order) = filter.needs().repeated else {
            return;
        };
        if self.repeated.iter().any(|t| t.wrap() == wrap) {
            return;
        }
        let mips = self
            .mips
            .get_or_insert_with(|| MipPyramid::new(&self.texture));
        let table = RepeatedTable::new(&self.texture, mips, order, wrap);
        self.repeated.push(table);
    }
}
