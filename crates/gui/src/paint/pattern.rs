//! Painting patterns (thesis A.3): which canvas pixels a tool paints. A
//! pattern is a function of the canvas position only, so it tiles in
//! canvas space and adjacent strokes join without a seam.

/// A painting pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pattern {
    /// Every pixel.
    Solid,
    /// 4×4 checks.
    Checks,
    /// Horizontal stripes, 2 on, 2 off.
    StripesH,
    /// Vertical stripes, 2 on, 2 off.
    StripesV,
    /// One dot in every 4×4 cell.
    Dots,
    /// Bricks 8 wide and 4 high, mortar one pixel, rows offset by half.
    Bricks,
    /// Half the pixels, by a fixed hash of the position.
    Noise,
}

impl Pattern {
    /// Every pattern, in the tool panel's order.
    pub const ALL: [Pattern; 7] = [
        Pattern::Solid,
        Pattern::Checks,
        Pattern::StripesH,
        Pattern::StripesV,
        Pattern::Dots,
        Pattern::Bricks,
        Pattern::Noise,
    ];

    /// Its name, for the panel and the accessibility tree.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Pattern::Solid => "solid",
            Pattern::Checks => "checks",
            Pattern::StripesH => "horizontal stripes",
            Pattern::StripesV => "vertical stripes",
            Pattern::Dots => "dots",
            Pattern::Bricks => "bricks",
            Pattern::Noise => "noise",
        }
    }

    /// Whether the pattern paints canvas pixel (x, y).
    #[must_use]
    pub fn covers(self, x: u32, y: u32) -> bool {
        match self {
            Pattern::Solid => true,
            Pattern::Checks => ((x / 4) + (y / 4)).is_multiple_of(2),
            Pattern::StripesH => (y / 2).is_multiple_of(2),
            Pattern::StripesV => (x / 2).is_multiple_of(2),
            Pattern::Dots => x % 4 == 1 && y % 4 == 1,
            Pattern::Bricks => {
                let row = y / 4;
                let shift = if row.is_multiple_of(2) { 0 } else { 4 };
                y % 4 != 3 && (x + shift) % 8 != 7
            }
            Pattern::Noise => {
                // A fixed integer hash (SplitMix-style) of the position.
                let mut h = u64::from(x) << 32 | u64::from(y);
                h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                (h ^ (h >> 31)) & 1 == 0
            }
        }
    }
}

/// How a painted (source) index combines with the canvas (destination)
/// index: the thesis's raster operations on a colour-mapped display,
/// applied to the 8-bit indices themselves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RasterOp {
    /// The source replaces the destination.
    Copy,
    /// source AND destination.
    And,
    /// source OR destination.
    Or,
    /// source XOR destination.
    Xor,
}

impl RasterOp {
    /// Every operation, in the panel's order.
    pub const ALL: [RasterOp; 4] = [RasterOp::Copy, RasterOp::And, RasterOp::Or, RasterOp::Xor];

    /// Its name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            RasterOp::Copy => "COPY",
            RasterOp::And => "AND",
            RasterOp::Or => "OR",
            RasterOp::Xor => "XOR",
        }
    }

    /// The index left on the canvas.
    #[inline]
    #[must_use]
    pub fn apply(self, src: u8, dst: u8) -> u8 {
        match self {
            RasterOp::Copy => src,
            RasterOp::And => src & dst,
            RasterOp::Or => src | dst,
            RasterOp::Xor => src ^ dst,
        }
    }
}
