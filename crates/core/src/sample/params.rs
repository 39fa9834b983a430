//! The typed payloads of filters: an [`Order`] of repeated integration, a
//! count of [`Samples`] per side, an `auto` [`Level`]. Each has an
//! `Option`-returning constructor, so that no invalid filter can be built.

/// The order of a repeated-integration filter (Heckbert): 1 to 4; order 1
/// is Crow's summed-area table.
///
/// # Guarantees
/// [`Order::get`] is from 1 to [`Order::MAX`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Order(pub(crate) u8);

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
pub struct Samples(pub(crate) u8);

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
pub struct Level(pub(crate) u8);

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
