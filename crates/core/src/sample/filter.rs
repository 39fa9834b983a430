//! The filter concept in one place: which filter ([`Filter`], with typed
//! payloads so that an invalid one cannot be built), how coordinates wrap
//! ([`Wrap`]), the colour space it averages in ([`FilterSpace`]), the
//! tables it reads ([`Needs`]) and the one dispatch from a filter to its
//! sampler type ([`Filter::with_sampler`]). Scene files name these; the
//! scene layer re-exports them.

use std::fmt;

use super::{
    Auto, Bilinear, Ewa, Jitter, Point, Repeated, Sampler, Sat, SatAdaptive, Super, Trilinear,
};
use crate::named::named_enum;

named_enum! {
    /// The colour space a filter averages in (thesis §5.3).
    FilterSpace {
        /// The texels' own (sRGB-encoded) values, channel by channel.
        Rgb = "rgb",
        /// Linear light: the sRGB decoding.
        Linear = "linear",
        /// CIE U*V*W*, from linear light (thesis eq. (1), (2)).
        Uvw = "uvw",
    }
}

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

/// The order of a repeated-integration filter (Heckbert): 1 to 4; order 1
/// is Crow's summed-area table.
///
/// # Guarantees
/// [`Order::get`] is from 1 to [`Order::MAX`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Order(u8);

impl Order {
    /// Order 1: Crow's summed-area table, `sat`.
    pub const SAT: Self = Self(1);
    /// The highest order.
    pub const MAX: u8 = 4;

    /// Order `n`, if it is from 1 to [`Order::MAX`].
    #[must_use]
    pub const fn new(n: u8) -> Option<Self> {
        if n >= 1 && n <= Self::MAX {
            Some(Self(n))
        } else {
            None
        }
    }

    /// The order, 1 to [`Order::MAX`].
    #[must_use]
    pub const fn get(self) -> u8 {
        self.0
    }
}

/// Samples per side of `super:N` and `jitter:N`.
///
/// # Guarantees
/// [`Samples::get`] is from 1 to [`MAX_SUPERSAMPLES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Samples(u8);

/// Largest N of `super:N` and `jitter:N`.
pub const MAX_SUPERSAMPLES: u8 = 16;

impl Samples {
    /// N samples per side, if N is from 1 to [`MAX_SUPERSAMPLES`].
    #[must_use]
    pub const fn new(n: u8) -> Option<Self> {
        if n >= 1 && n <= MAX_SUPERSAMPLES {
            Some(Self(n))
        } else {
            None
        }
    }

    /// Samples per side.
    #[must_use]
    pub const fn get(self) -> u8 {
        self.0
    }
}

/// A quality level of `auto`: 0 (fastest) to [`Level::MAX`] (best).
///
/// # Guarantees
/// [`Level::get`] is from 0 to [`Level::MAX`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Level(u8);

impl Level {
    /// The best level.
    pub const MAX: u8 = 4;

    /// Level `level`, if it is at most [`Level::MAX`].
    #[must_use]
    pub const fn new(level: u8) -> Option<Self> {
        if level <= Self::MAX {
            Some(Self(level))
        } else {
            None
        }
    }

    /// The level of quality `q` in [0, 1]: round(4·q), `q` clamped (NaN
    /// gives 0).
    #[must_use]
    pub fn of_quality(q: f64) -> Self {
        Self((q.clamp(0.0, 1.0) * 4.0).round() as u8)
    }

    /// The level, 0 to [`Level::MAX`].
    #[must_use]
    pub const fn get(self) -> u8 {
        self.0
    }

    /// The quality in [0, 1] this level stands for: level / 4.
    #[must_use]
    pub fn quality(self) -> f64 {
        f64::from(self.0) / 4.0
    }
}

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
            "auto" => Self::Auto(Level::of_quality(0.5)),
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

/// The tables a sampler reads besides the texels; `prepare` builds only
/// these.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// Williams's pyramid.
    pub mips: bool,
    /// Crow's summed-area table.
    pub sat: bool,
    /// Heckbert's repeated-integration tables of this order (2–4), one per
    /// wrap mode.
    pub repeated: Option<Order>,
}

/// What to do with a filter's sampler, whatever its type: the argument of
/// [`Filter::with_sampler`] (a generic closure, which Rust lacks).
pub trait WithSampler {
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
}
