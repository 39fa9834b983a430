//! Scan conversion in screen order (thesis §5.4): edge functions over
//! snapped vertices, with the top-left fill rule.
//!
//! Vertices snap to 1/256 pixel ([`SUBPIXEL`]); edge functions are exact
//! in i64. A pixel is covered when its centre is strictly inside all three
//! edges, or on an edge that is a top or left edge — so triangles sharing
//! an edge cover each pixel along it exactly once (watertight).
//!
//! Attributes are interpolated with barycentrics from the edge functions:
//! depth (z/w) linearly, (u, v), intensity and normal either
//! perspective-correct (through 1/w) or affinely; the normal only for pixel
//! operations that ask for it. The uv footprint — (u, v) and its
//! derivatives along x and y — is computed here, in [`Setup::lanes`],
//! and nowhere else (a mapped layer's comes from its mapping); so are the
//! screen derivatives of depth and of the unit normal
//! that the mappings of §4 difference ([`SurfaceDerivatives`], computed
//! only for pixel operations that ask for the surface).

use glam::{Vec2, Vec3};

use super::clip::ClipVert;

mod lanes;

pub(crate) use lanes::{LANES, Lanes};

/// Sub-pixel bits of snapped vertex coordinates.
pub const SUBPIXEL: i32 = 8;
const ONE: i64 = 1 << SUBPIXEL;
const HALF: i64 = ONE / 2;

/// A projected vertex: snapped pixel position, depth, 1/w, attributes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ScreenVert {
    /// x in 1/256 pixels.
    pub x: i32,
    /// y in 1/256 pixels (down).
    pub y: i32,
    /// Depth z/w: 1 near, 0 far.
    pub z: f32,
    /// 1/w.
    pub iw: f32,
    /// (u, v).
    pub uv: Vec2,
    /// Gouraud's light: diffuse and specular intensity.
    pub shade: Vec2,
    /// World-space normal.
    pub normal: Vec3,
}

impl ScreenVert {
    /// Projects a clip vertex with w > 0 onto a `width × height` screen.
    #[inline]
    pub(crate) fn project(v: &ClipVert, width: u32, height: u32) -> Self {
        let iw = 1.0 / v.pos.w;
        let scale = ONE as f32;
        let x = (v.pos.x * iw + 1.0) * 0.5 * width as f32;
        let y = (1.0 - v.pos.y * iw) * 0.5 * height as f32;
        Self {
            x: (x * scale).round() as i32,
            y: (y * scale).round() as i32,
            z: v.pos.z * iw,
            iw,
            uv: v.uv,
            shade: v.shade,
            normal: v.normal,
        }
    }
}

/// Twice the signed area of (a, b, c) in 1/256² pixels; positive when the
/// triangle runs counter-clockwise as seen on screen — a front face.
#[inline]
pub(crate) fn signed_area(a: &ScreenVert, b: &ScreenVert, c: &ScreenVert) -> i64 {
    let (ax, ay) = (i64::from(a.x), i64::from(a.y));
    (i64::from(c.x) - ax) * (i64::from(b.y) - ay) - (i64::from(b.x) - ax) * (i64::from(c.y) - ay)
}

/// A triangle ready for scan conversion: vertices ordered so that
/// [`signed_area`] is positive, and the pixel rows it may touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RasterTri {
    pub v: [ScreenVert; 3],
    /// Index of the prepared model it belongs to.
    pub model: u32,
    /// First and last pixel row whose centre it may cover.
    pub rows: [i32; 2],
}

impl RasterTri {
    /// Orders `v` for scan conversion; `None` for zero area or no pixel
    /// rows on a `height`-row screen.
    pub(crate) fn new(mut v: [ScreenVert; 3], model: u32, height: u32) -> Option<Self> {
        let area = signed_area(&v[0], &v[1], &v[2]);
        if area == 0 {
            return None;
        }
        if area < 0 {
            v.swap(1, 2);
        }
        let lo = v.iter().map(|p| p.y).min().unwrap_or(0);
        let hi = v.iter().map(|p| p.y).max().unwrap_or(0);
        let rows = [
            first_centre(i64::from(lo)).max(0),
            last_centre(i64::from(hi)).min(height as i64 - 1),
        ];
        (rows[0] <= rows[1]).then(|| Self {
            v,
            model,
            rows: [rows[0] as i32, rows[1] as i32],
        })
    }
}

/// First pixel whose centre is at or after `c` (in 1/256 pixels).
fn first_centre(c: i64) -> i64 {
    (c - HALF + ONE - 1).div_euclid(ONE)
}

/// Last pixel whose centre is at or before `c`.
fn last_centre(c: i64) -> i64 {
    (c - HALF).div_euclid(ONE)
}

/// One edge function `E(p) = a·x + b·y + c` (positive inside) with its
/// top-left bias.
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: i64,
    b: i64,
    c: i64,
    bias: i64,
}

impl Edge {
    /// The edge from p to q of a triangle with positive [`signed_area`].
    fn new(p: &ScreenVert, q: &ScreenVert) -> Self {
        let (px, py, qx, qy) = (
            i64::from(p.x),
            i64::from(p.y),
            i64::from(q.x),
            i64::from(q.y),
        );
        // E(r) = (r.x − p.x)(q.y − p.y) − (q.x − p.x)(r.y − p.y)
        let a = qy - py;
        let b = -(qx - px);
        let c = -(a * px + b * py);
        // Counter-clockwise on screen (y down): a top edge runs left
        // (dy = 0, dx < 0), a left edge runs down (dy > 0). Only those own
        // the pixels whose centres lie exactly on them.
        let (dx, dy) = (qx - px, qy - py);
        let top_left = dy > 0 || (dy == 0 && dx < 0);
        Self {
            a,
            b,
            c,
            bias: if top_left { 0 } else { -1 },
        }
    }

    #[inline]
    fn at(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }
}

/// What the rasterizer hands a pixel: interpolated values at its centre.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Fragment {
    /// Depth z/w.
    pub z: f32,
    /// Surface parameters at the pixel centre.
    pub uv: Vec2,
    /// ∂(u, v)/∂x and ∂(u, v)/∂y, per pixel (zero unless asked for).
    pub d_dx: Vec2,
    /// See `d_dx`.
    pub d_dy: Vec2,
    /// Gouraud's light: diffuse and specular intensity.
    pub shade: Vec2,
    /// Unit normal (zero unless asked for).
    pub normal: Vec3,
}

/// The screen derivatives of a fragment's depth and unit normal, for the
/// mappings of §4 (apart from [`Fragment`], so that the uv path copies
/// none of it).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SurfaceDerivatives {
    /// ∂(z/w)/∂x and ∂(z/w)/∂y.
    pub dz: Vec2,
    /// ∂n/∂x and ∂n/∂y of the unit normal.
    pub dn: [Vec3; 2],
}

/// What a pixel operation needs of each fragment beyond depth, (u, v)
/// and Gouraud's light: chosen once per frame, each a loop of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Needs {
    /// Nothing more (the (u, v) derivatives if the op reads them).
    Plain,
    /// The unit normal (per-pixel light).
    Normal,
    /// The surface: the unit normal with its derivatives and those of
    /// depth (for the mappings of §4).
    Surface,
    /// The surface and the (u, v) derivatives whatever the op's filter
    /// (bump layers read the footprint's Jacobian).
    SurfaceAndFootprint,
}

impl Needs {
    const PLAIN: u8 = 0;
    const NORMAL: u8 = 1;
    const SURFACE: u8 = 2;
    const SURFACE_AND_FOOTPRINT: u8 = 3;
}

/// Per-pixel work: decides (by depth) whether to take a fragment and
/// what to write.
pub(crate) trait PixelOp {
    /// Whether fragments need the (u, v) derivatives.
    const NEEDS_DERIVATIVES: bool;
    /// Moves to the row whose first pixel is at `offset` in the op's
    /// buffers.
    fn set_row(&mut self, offset: usize);
    /// Handles the fragment at column `x` of the current row; returns
    /// whether the pixel was shaded.
    fn pixel(&mut self, x: usize, model: u32, frag: &Fragment) -> bool;
    /// Handles the covered pixels `x..x + n` of the current row (n ≤
    /// [`LANES`]), their values in `lanes`, when the op [`PixelOp::needs`]
    /// nothing more; returns how many were shaded.
    #[inline]
    fn pixels(&mut self, x: usize, n: usize, model: u32, lanes: &Lanes) -> u64 {
        pixels_one_at_a_time(self, x, n, model, lanes)
    }
    /// What fragments need besides.
    fn needs(&self) -> Needs {
        Needs::Plain
    }
    /// [`PixelOp::pixel`] with the surface's derivatives, when
    /// [`PixelOp::needs`] the surface.
    fn pixel_on_surface(
        &mut self,
        x: usize,
        model: u32,
        frag: &Fragment,
        _derivatives: &SurfaceDerivatives,
    ) -> bool {
        self.pixel(x, model, frag)
    }
}

/// [`PixelOp::pixels`] by [`PixelOp::pixel`], lane by lane.
#[inline]
pub(crate) fn pixels_one_at_a_time<P: PixelOp + ?Sized>(
    op: &mut P,
    x: usize,
    n: usize,
    model: u32,
    lanes: &Lanes,
) -> u64 {
    (0..n)
        .map(|j| u64::from(op.pixel(x + j, model, &lanes.fragment(j))))
        .sum()
}

/// Σ a_k·w_k over a triangle's three vertices.
#[inline]
fn dot(a: &[f32; 3], w: &[f32; 3]) -> f32 {
    a[0] * w[0] + a[1] * w[1] + a[2] * w[2]
}

/// The covered spans of a triangle's rows, walked down one row at a time.
/// Pixel `x0 + j` of a row is inside edge k when v + s·j ≥ 0, v its value
/// (plus bias) at `x0`, s its step along x: the span's end on that edge is
/// the first such j (s > 0) or the last (s < 0). Each end is found by
/// division once, at the first row; a row down adds the edge's step along
/// y to v, so the end moves by ⌊step/|s|⌋ and maybe one more, which the
/// excess v + s·j ∈ [0, |s|) tells exactly (an integer DDA).
pub(crate) struct Walk {
    /// The last offset, `x1 − x0`, and the first column.
    width: i64,
    x0: i64,
    edges: [EdgeWalk; 3],
}

/// One edge of a [`Walk`].
#[derive(Clone, Copy, Default)]
struct EdgeWalk {
    /// The edge's value at column `x0` of the row (without bias), its
    /// top-left bias, its steps along x (`a·ONE`) and y (`b·ONE`).
    at: i64,
    bias: i64,
    step: i64,
    dy: i64,
    /// The span's end on the edge (where the step is not 0).
    end: i64,
    /// v + bias + s·end, in [0, |s|).
    excess: i64,
    /// The step along y as ⌊dy/|s|⌋ and its remainder.
    carry: (i64, i64),
    /// |s|, or `i64::MAX` where s = 0 (so the excess never overflows and
    /// the end stays put).
    size: i64,
    /// How the end moves per unit of carry: −1 (s > 0), 1 (s < 0), 0.
    sign: i64,
}

impl Walk {
    /// The current row's covered span `lo..=hi` with the edge values at
    /// `lo` (`None` if it has none), moving on to the next row. Branch
    /// free per edge (selects), as the edges' kinds change from one
    /// small triangle to the next.
    #[inline]
    fn next(&mut self) -> Option<(i64, i64, [i64; 3])> {
        let (mut lo, mut hi) = (0, self.width);
        for e in &self.edges {
            lo = lo.max(if e.step > 0 { e.end } else { i64::MIN });
            let bound = if e.step < 0 {
                e.end
            } else if e.step == 0 && e.at + e.bias < 0 {
                -1
            } else {
                i64::MAX
            };
            hi = hi.min(bound);
        }
        let span = (lo <= hi).then(|| {
            let ev = self.edges.map(|e| e.at + e.step * lo);
            (self.x0 + lo, self.x0 + hi, ev)
        });
        for e in &mut self.edges {
            e.at += e.dy;
            let (q, r) = e.carry;
            let x = e.excess + r;
            let over = x >= e.size;
            e.excess = if over { x - e.size } else { x };
            e.end += e.sign * (q + i64::from(over));
        }
        span
    }
}

/// A triangle's edge functions and attribute planes.
pub(crate) struct Setup {
    e: [Edge; 3],
    inv_area: f32,
    /// Attributes at the three vertices: z, 1/w, u·q, v·q, shade·q with q
    /// = 1/w (perspective) or 1 (affine).
    z: [f32; 3],
    q: [f32; 3],
    uq: [f32; 3],
    vq: [f32; 3],
    sq: [f32; 3],
    /// The specular part of Gouraud's light, times q, if any vertex has
    /// one (else the fragments' is 0 without interpolating it).
    spq: Option<[f32; 3]>,
    nq: [Vec3; 3],
    /// Derivatives of the barycentrics per pixel step in x and y.
    dl_dx: [f32; 3],
    dl_dy: [f32; 3],
    x_range: [i64; 2],
}

impl Setup {
    /// Sets up `t` for pixel columns `0..width`.
    pub(crate) fn new(t: &RasterTri, width: u32, perspective: bool) -> Self {
        let [p0, p1, p2] = &t.v;
        // λ0 is opposite p0, so it is edge p1 → p2.
        let e = [Edge::new(p1, p2), Edge::new(p2, p0), Edge::new(p0, p1)];
        let area = signed_area(p0, p1, p2) as f32;
        let inv_area = 1.0 / area;
        let q = if perspective {
            t.v.map(|v| v.iw)
        } else {
            [1.0; 3]
        };
        let lo = t.v.iter().map(|p| p.x).min().unwrap_or(0);
        let hi = t.v.iter().map(|p| p.x).max().unwrap_or(0);
        Self {
            inv_area,
            z: t.v.map(|v| v.z),
            q,
            uq: [0, 1, 2].map(|k| t.v[k].uv.x * q[k]),
            vq: [0, 1, 2].map(|k| t.v[k].uv.y * q[k]),
            sq: [0, 1, 2].map(|k| t.v[k].shade.x * q[k]),
            spq: t
                .v
                .iter()
                .any(|v| v.shade.y != 0.0)
                .then(|| [0, 1, 2].map(|k| t.v[k].shade.y * q[k])),
            nq: [0, 1, 2].map(|k| t.v[k].normal * q[k]),
            dl_dx: e.map(|e| (e.a * ONE) as f32 * inv_area),
            dl_dy: e.map(|e| (e.b * ONE) as f32 * inv_area),
            x_range: [
                first_centre(i64::from(lo)).max(0),
                last_centre(i64::from(hi)).min(i64::from(width) - 1),
            ],
            e,
        }
    }

    /// The unit normal n̂ = n/|n| at barycentrics `l` (n = Σ nq·λ / Q) into
    /// `frag`, with its screen derivatives — ∂n̂ = (∂n − n̂(n̂·∂n))/|n|, ∂n by
    /// the quotient rule as in [`Setup::lanes`] — and those of depth.
    /// Out of line, so that the uv path's loop stays small.
    #[inline(never)]
    fn surface(&self, l: [f32; 3], frag: &mut Fragment) -> SurfaceDerivatives {
        let qq = dot(&self.q, &l);
        let inv = 1.0 / qq;
        let (unit, nsum, len) = self.unit_normal(inv, &l);
        if len <= 0.0 || !len.is_finite() {
            return SurfaceDerivatives::default();
        }
        let d = |dl: &[f32; 3]| {
            let qx = dot(&self.q, dl);
            let nx = self.nq[0] * dl[0] + self.nq[1] * dl[1] + self.nq[2] * dl[2];
            let dn = (nx * qq - nsum * qx) * (inv * inv);
            (dn - unit * unit.dot(dn)) / len
        };
        frag.normal = unit;
        SurfaceDerivatives {
            dn: [d(&self.dl_dx), d(&self.dl_dy)],
            dz: Vec2::new(dot(&self.z, &self.dl_dx), dot(&self.z, &self.dl_dy)),
        }
    }

    /// The unit normal at barycentrics `l` with 1/Q = `inv` (zero where
    /// it vanishes), with Σ nq·λ and the length it was divided by: one
    /// formula for per-pixel light and the surface alike, so that their
    /// normals agree to the bit.
    #[inline]
    fn unit_normal(&self, inv: f32, l: &[f32; 3]) -> (Vec3, Vec3, f32) {
        let nsum = self.nq[0] * l[0] + self.nq[1] * l[1] + self.nq[2] * l[2];
        let n = nsum * inv;
        let len = n.length();
        if len > 0.0 && len.is_finite() {
            (n / len, nsum, len)
        } else {
            (Vec3::ZERO, nsum, len)
        }
    }

    /// [`Setup::row`] for the needs `NEEDS` (a [`Needs`] constant): the
    /// row's covered span, `lo..=hi` with the edge functions at `lo`, its
    /// fragments interpolated
    /// [`LANES`] at a time (the same operations in the same order as one
    /// at a time, so the same bits) and handed to `op` in order.
    #[inline(always)]
    fn row_of<P: PixelOp, const NEEDS: u8>(
        &self,
        span: Option<(i64, i64, [i64; 3])>,
        model: u32,
        op: &mut P,
        lanes: &mut Lanes,
    ) -> u64 {
        let surface = NEEDS >= Needs::SURFACE;
        let derivatives = P::NEEDS_DERIVATIVES || NEEDS == Needs::SURFACE_AND_FOOTPRINT;
        let normal = NEEDS == Needs::NORMAL;
        let Some((lo, hi, mut ev)) = span else {
            return 0;
        };
        let step = self.e.map(|e| e.a * ONE);
        let mut shaded = 0;
        let mut x = lo;
        while x <= hi {
            let n = ((hi - x + 1) as usize).min(LANES);
            self.lanes(&ev, &step, derivatives, lanes);
            if NEEDS == Needs::PLAIN {
                // The eight at once (the op may test and queue them as
                // vectors).
                shaded += op.pixels(x as usize, n, model, lanes);
            } else {
                for j in 0..n {
                    let l = [lanes.l[0][j], lanes.l[1][j], lanes.l[2][j]];
                    let mut frag = lanes.fragment(j);
                    if normal {
                        frag.normal = self.unit_normal(lanes.inv[j], &l).0;
                    }
                    let xj = (x as usize) + j;
                    shaded += u64::from(if surface {
                        let derivatives = self.surface(l, &mut frag);
                        op.pixel_on_surface(xj, model, &frag, &derivatives)
                    } else {
                        op.pixel(xj, model, &frag)
                    });
                }
            }
            for k in 0..3 {
                ev[k] += step[k] * n as i64;
            }
            x += n as i64;
        }
        shaded
    }

    /// The walk of the covered spans from row `y` down (see [`Walk`]).
    pub(crate) fn walk(&self, y: i64) -> Walk {
        let [x0, x1] = self.x_range;
        let (cx, cy) = (x0 * ONE + HALF, y * ONE + HALF);
        Walk {
            width: x1 - x0,
            x0,
            edges: self.e.map(|e| {
                let (at, step, dy) = (e.at(cx, cy), e.a * ONE, e.b * ONE);
                let mut w = EdgeWalk {
                    at,
                    bias: e.bias,
                    step,
                    dy,
                    size: i64::MAX,
                    ..EdgeWalk::default()
                };
                if step != 0 {
                    // With S = |s| and v = value + bias: the first j with
                    // v + s·j ≥ 0 (s > 0) is −⌊v/S⌋, the last (s < 0) ⌊v/S⌋;
                    // the excess v + s·j at it is v mod S either way.
                    let (v, s) = (at + e.bias, step.abs());
                    let q = v.div_euclid(s);
                    w.end = if step > 0 { -q } else { q };
                    w.excess = v.rem_euclid(s);
                    w.carry = (dy.div_euclid(s), dy.rem_euclid(s));
                    w.size = s;
                    w.sign = -step.signum();
                }
                w
            }),
        }
    }

    /// Scan-converts the next pixel row of `walk`, calling `op` for each
    /// covered pixel (`lanes` is scratch, kept by the caller so that no
    /// row clears it); returns how many it shaded.
    #[inline]
    pub(crate) fn row<P: PixelOp>(
        &self,
        walk: &mut Walk,
        model: u32,
        op: &mut P,
        lanes: &mut Lanes,
    ) -> u64 {
        // A loop for each, so that the uv path's is the one it always was.
        let span = walk.next();
        match op.needs() {
            Needs::Plain => self.row_of::<P, { Needs::PLAIN }>(span, model, op, lanes),
            Needs::Normal => self.row_of::<P, { Needs::NORMAL }>(span, model, op, lanes),
            Needs::Surface => self.row_of::<P, { Needs::SURFACE }>(span, model, op, lanes),
            Needs::SurfaceAndFootprint => {
                self.row_of::<P, { Needs::SURFACE_AND_FOOTPRINT }>(span, model, op, lanes)
            }
        }
    }

    /// Depth at pixel centre (x, y) on the triangle's plane.
    #[inline]
    pub(crate) fn depth_at(&self, x: f32, y: f32) -> f32 {
        let (cx, cy) = (f64::from(x) * ONE as f64, f64::from(y) * ONE as f64);
        let l = self.e.map(|e| {
            ((e.a as f64 * cx + e.b as f64 * cy + e.c as f64) * f64::from(self.inv_area)) as f32
        });
        dot(&self.z, &l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    /// Records the fragments a triangle produces, with their surface
    /// derivatives.
    struct Record {
        row: usize,
        seen: Vec<(usize, (Fragment, SurfaceDerivatives))>,
    }

    impl PixelOp for Record {
        const NEEDS_DERIVATIVES: bool = true;
        fn set_row(&mut self, offset: usize) {
            self.row = offset;
        }
        fn pixel(&mut self, _x: usize, _model: u32, _frag: &Fragment) -> bool {
            unreachable!("the surface is asked for")
        }
        fn needs(&self) -> Needs {
            Needs::Surface
        }
        fn pixel_on_surface(
            &mut self,
            x: usize,
            _model: u32,
            frag: &Fragment,
            d: &SurfaceDerivatives,
        ) -> bool {
            self.seen.push((self.row + x, (*frag, *d)));
            true
        }
    }

    /// Counts covered pixels by row and column.
    struct Covered {
        row: usize,
        seen: Vec<usize>,
    }

    impl PixelOp for Covered {
        const NEEDS_DERIVATIVES: bool = false;
        fn set_row(&mut self, offset: usize) {
            self.row = offset;
        }
        fn pixel(&mut self, x: usize, _model: u32, _frag: &Fragment) -> bool {
            self.seen.push(self.row + x);
            true
        }
    }

    #[test]
    fn row_spans_cover_exactly_the_pixels_the_edge_test_does() {
        // Random snapped triangles, thin, steep, level-edged and partly off
        // screen, against the edge functions tested at every pixel centre.
        let (w, h) = (48u32, 40u32);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |lo: i32, hi: i32| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            lo + (seed % (hi - lo) as u64) as i32
        };
        let mut total = 0;
        for n in 0..3000 {
            let span = if n % 3 == 0 {
                6 * ONE as i32
            } else {
                60 * ONE as i32
            };
            let (bx, by) = (
                next(-8 * ONE as i32, 56 * ONE as i32),
                next(-8 * ONE as i32, 48 * ONE as i32),
            );
            let mut v = [0, 1, 2].map(|_| ScreenVert {
                x: bx + next(-span, span),
                y: by + next(-span, span),
                ..ScreenVert::default()
            });
            if n % 5 == 0 {
                // A level edge, on a pixel centre's row now and then.
                v[1].y = v[0].y;
                if n % 10 == 0 {
                    v[0].y = v[0].y / ONE as i32 * ONE as i32 + HALF as i32;
                    v[1].y = v[0].y;
                }
            }
            if n % 7 == 0 {
                // On pixel centres: edges run through the centres of the
                // rows they cross now and then, exactly.
                for p in &mut v {
                    p.x = p.x / ONE as i32 * ONE as i32 + HALF as i32;
                    p.y = p.y / ONE as i32 * ONE as i32 + HALF as i32;
                }
            }
            let Some(t) = RasterTri::new(v, 0, h) else {
                continue;
            };
            let setup = Setup::new(&t, w, false);
            // The walk from the first row, and from a later one (as a band
            // boundary starts it).
            let walked = |from: i32| {
                let mut got = Covered {
                    row: 0,
                    seen: Vec::new(),
                };
                let mut walk = setup.walk(i64::from(from));
                for y in from..=t.rows[1] {
                    got.set_row(y as usize * w as usize);
                    setup.row(&mut walk, 0, &mut got, &mut Lanes::default());
                }
                got.seen
            };
            let mid = (t.rows[0] + t.rows[1] + 1) / 2;
            let (got, from_mid) = (walked(t.rows[0]), walked(mid));
            let e = [
                Edge::new(&t.v[1], &t.v[2]),
                Edge::new(&t.v[2], &t.v[0]),
                Edge::new(&t.v[0], &t.v[1]),
            ];
            let mut want = Vec::new();
            for y in 0..i64::from(h) {
                for x in 0..i64::from(w) {
                    let (cx, cy) = (x * ONE + HALF, y * ONE + HALF);
                    if e.iter().all(|e| e.at(cx, cy) + e.bias >= 0) {
                        want.push((y * i64::from(w) + x) as usize);
                    }
                }
            }
            assert_eq!(got, want, "triangle {n}: {:?}", t.v.map(|v| (v.x, v.y)));
            let below = mid as usize * w as usize;
            let want_below: Vec<usize> = want.iter().copied().filter(|&i| i >= below).collect();
            assert_eq!(from_mid, want_below, "triangle {n} from row {mid}");
            total += want.len();
        }
        assert!(total > 100_000, "{total}");
    }

    #[test]
    fn footprint_derivatives_match_finite_differences() {
        // A triangle leaning away in perspective: w grows across it.
        let (w, h) = (64u32, 64u32);
        let clip = [
            (Vec4::new(-0.9, -0.9, 0.1, 1.0), Vec2::new(0.0, 0.0)),
            (Vec4::new(3.0, -2.0, 0.1, 4.0), Vec2::new(1.0, 0.0)),
            (Vec4::new(-1.2, 2.4, 0.1, 3.0), Vec2::new(0.0, 1.0)),
        ];
        let normals = [Vec3::X, Vec3::Y, Vec3::Z];
        let v = [0, 1, 2].map(|k| {
            let (pos, uv) = clip[k];
            let normal = normals[k];
            ScreenVert::project(
                &ClipVert {
                    pos,
                    uv,
                    shade: Vec2::ONE,
                    normal,
                },
                w,
                h,
            )
        });
        let t = RasterTri::new(v, 0, h).unwrap();
        let setup = Setup::new(&t, w, true);
        let mut rec = Record {
            row: 0,
            seen: Vec::new(),
        };
        let mut walk = setup.walk(i64::from(t.rows[0]));
        for y in t.rows[0]..=t.rows[1] {
            rec.set_row(y as usize * w as usize);
            setup.row(&mut walk, 0, &mut rec, &mut Lanes::default());
        }
        let at: std::collections::HashMap<usize, (Fragment, SurfaceDerivatives)> =
            rec.seen.iter().copied().collect();
        let mut checked = 0;
        for (&i, (f, sd)) in &at {
            let get = |k: usize| at.get(&k).map(|e| e.0);
            let (l, r, u, d) = (
                get(i - 1),
                get(i + 1),
                get(i - w as usize),
                get(i + w as usize),
            );
            if let (Some(l), Some(r), Some(u), Some(d)) = (l, r, u, d) {
                let dx = (r.uv - l.uv) / 2.0;
                let dy = (d.uv - u.uv) / 2.0;
                let scale = f.d_dx.length().max(f.d_dy.length());
                assert!(
                    (dx - f.d_dx).length() < 0.02 * scale,
                    "{:?} vs {:?}",
                    dx,
                    f.d_dx
                );
                assert!(
                    (dy - f.d_dy).length() < 0.02 * scale,
                    "{:?} vs {:?}",
                    dy,
                    f.d_dy
                );
                // Depth is affine on screen: its differences are exact.
                let dz = Vec2::new((r.z - l.z) / 2.0, (d.z - u.z) / 2.0);
                assert!((dz - sd.dz).length() < 1e-4 * sd.dz.length().max(1e-6));
                // The unit normal's derivatives.
                let dn = [(r.normal - l.normal) / 2.0, (d.normal - u.normal) / 2.0];
                for (want, got) in dn.iter().zip(sd.dn) {
                    let scale = sd.dn[0].length().max(sd.dn[1].length());
                    assert!((*want - got).length() < 0.03 * scale, "{want:?} vs {got:?}");
                }
                checked += 1;
            }
        }
        assert!(checked > 300, "{checked}");
        // The normal is the perspective-correct blend of the vertex normals
        // with the same weights as (u, v): (1 − u − v, u, v), normalised.
        for (f, _) in at.values() {
            let want =
                (normals[0] * (1.0 - f.uv.x - f.uv.y) + normals[1] * f.uv.x + normals[2] * f.uv.y)
                    .normalize();
            assert!(
                (f.normal - want).length() < 1e-4,
                "{:?} vs {want:?}",
                f.normal
            );
        }
    }
}
