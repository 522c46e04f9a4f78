//! Vertical wall boxes and rocks, and the uniform grid that finds the few
//! near a point, so the cost of a contact query does not grow with the size
//! of a maze.

use serde::{Deserialize, Serialize};

/// An obstacle standing on the ground (z from 0 to `height_m`): an
/// axis-aligned vertical box, or a rock, the vertical cylinder whose
/// footprint is the disc inscribed in the square `min`–`max` (SPEC §10's
/// clutter). The box is also the rock's bounds, which is all the grid needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallBox {
    /// Minimum corner (x, y), m.
    pub min: [f64; 2],
    /// Maximum corner (x, y), m.
    pub max: [f64; 2],
    /// Height, m.
    pub height_m: f64,
    /// A box or a rock.
    #[serde(default)]
    pub shape: WallShape,
}

/// The shape of a [`WallBox`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallShape {
    /// The box itself: walls.
    #[default]
    Box,
    /// The vertical cylinder inscribed in it: rocks.
    Cylinder,
}

impl WallBox {
    /// A box from `min` to `max`, `height_m` tall.
    pub fn block(min: [f64; 2], max: [f64; 2], height_m: f64) -> WallBox {
        WallBox { min, max, height_m, shape: WallShape::Box }
    }

    /// A rock: a vertical cylinder of `radius_m` about `centre`, `height_m` tall.
    pub fn rock(centre: [f64; 2], radius_m: f64, height_m: f64) -> WallBox {
        WallBox {
            min: [centre[0] - radius_m, centre[1] - radius_m],
            max: [centre[0] + radius_m, centre[1] + radius_m],
            height_m,
            shape: WallShape::Cylinder,
        }
    }

    /// A rock's centre and radius, m (the box's centre and half width).
    fn disc(&self) -> ([f64; 2], f64) {
        ([0.5 * (self.min[0] + self.max[0]), 0.5 * (self.min[1] + self.max[1])], 0.5 * (self.max[0] - self.min[0]))
    }

    /// Whether (x, y) lies within the footprint.
    pub fn covers(&self, x: f64, y: f64) -> bool {
        match self.shape {
            WallShape::Box => (self.min[0]..=self.max[0]).contains(&x) && (self.min[1]..=self.max[1]).contains(&y),
            WallShape::Cylinder => {
                let (c, r) = self.disc();
                (x - c[0]).powi(2) + (y - c[1]).powi(2) <= r * r
            }
        }
    }

    /// Contact of a sphere at `centre` (z above the ground) with this
    /// obstacle: the outward normal and the depth, m, or `None` when apart.
    pub(crate) fn sphere_contact(&self, centre: &crate::Vec3, radius: f64) -> Option<(crate::Vec3, f64)> {
        match self.shape {
            WallShape::Box => crate::sim::sphere_box(centre, radius, self),
            WallShape::Cylinder => {
                let (c, r) = self.disc();
                sphere_cylinder(centre, radius, c, r, self.height_m)
            }
        }
    }
}

/// Contact of a sphere with a vertical cylinder of radius `r` about `c`,
/// from the ground to `height_m`: the closest point of the solid cylinder,
/// or from inside, the nearest of its side and its top.
fn sphere_cylinder(centre: &crate::Vec3, radius: f64, c: [f64; 2], r: f64, height_m: f64) -> Option<(crate::Vec3, f64)> {
    use crate::Vec3;
    let (dx, dy) = (centre.x - c[0], centre.y - c[1]);
    let d_xy = (dx * dx + dy * dy).sqrt();
    let (ux, uy) = if d_xy > 1e-12 { (dx / d_xy, dy / d_xy) } else { (1.0, 0.0) };
    let inside_disc = d_xy <= r;
    let z = centre.z.clamp(0.0, height_m);
    if inside_disc && centre.z >= 0.0 && centre.z <= height_m {
        // Centre inside: out through the side or the top, whichever is nearer.
        let (side, top) = (r - d_xy, height_m - centre.z);
        return Some(if side < top { (Vec3::new(ux, uy, 0.0), radius + side) } else { (Vec3::z(), radius + top) });
    }
    let closest = if inside_disc { Vec3::new(centre.x, centre.y, z) } else { Vec3::new(c[0] + ux * r, c[1] + uy * r, z) };
    let gap = centre - closest;
    let dist2 = gap.norm_squared();
    if dist2 >= radius * radius || dist2 <= 1e-24 {
        return None;
    }
    let dist = dist2.sqrt();
    Some((gap / dist, radius - dist))
}

/// Boxes bucketed by a uniform grid (compressed rows: `cell_start[c]..cell_start[c+1]`
/// indexes `items`). A box is listed in every cell its footprint, grown by
/// `reach`, overlaps, so a point query needs to look in one cell only.
#[derive(Clone, Debug, Default)]
pub struct WallGrid {
    /// All boxes.
    pub boxes: Vec<WallBox>,
    origin: [f64; 2],
    cell_m: f64,
    nx: usize,
    ny: usize,
    cell_start: Vec<u32>,
    items: Vec<u32>,
}

impl WallGrid {
    /// Builds the grid; `reach` is the largest distance (m) at which a query
    /// point can touch a box (the sphere radius).
    pub fn new(boxes: Vec<WallBox>, cell_m: f64, reach: f64) -> Self {
        if boxes.is_empty() {
            return WallGrid { cell_m, ..Default::default() };
        }
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for b in &boxes {
            for k in 0..2 {
                lo[k] = lo[k].min(b.min[k] - reach);
                hi[k] = hi[k].max(b.max[k] + reach);
            }
        }
        let nx = (((hi[0] - lo[0]) / cell_m).ceil() as usize).max(1);
        let ny = (((hi[1] - lo[1]) / cell_m).ceil() as usize).max(1);
        let cell_range = |b: &WallBox, k: usize, n: usize| {
            let a = (((b.min[k] - reach - lo[k]) / cell_m).floor().max(0.0)) as usize;
            let z = (((b.max[k] + reach - lo[k]) / cell_m).floor().max(0.0) as usize).min(n - 1);
            a..=z
        };
        let mut counts = vec![0u32; nx * ny + 1];
        for b in &boxes {
            for iy in cell_range(b, 1, ny) {
                for ix in cell_range(b, 0, nx) {
                    counts[iy * nx + ix + 1] += 1;
                }
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[nx * ny] as usize];
        for (i, b) in boxes.iter().enumerate() {
            for iy in cell_range(b, 1, ny) {
                for ix in cell_range(b, 0, nx) {
                    let c = iy * nx + ix;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        WallGrid { boxes, origin: lo, cell_m, nx, ny, cell_start: counts, items }
    }

    /// Distance along the horizontal ray from `origin` in the unit direction
    /// `dir` to the first box taller than `z_m` it meets, if within `max_m`;
    /// 0 when `origin` is inside one. Walks the grid's cells along the ray
    /// (Amanatides & Woo), so it tests only the boxes listed there.
    pub fn cast_ray(&self, origin: [f64; 2], dir: [f64; 2], z_m: f64, max_m: f64) -> Option<f64> {
        if self.nx == 0 {
            return None;
        }
        let cell = |k: usize, v: f64| ((v - self.origin[k]) / self.cell_m).floor() as i64;
        let (mut ix, mut iy) = (cell(0, origin[0]), cell(1, origin[1]));
        // Per axis: the step, the ray length to the next cell border, and per cell.
        let axis = |k: usize, i: i64| -> (i64, f64, f64) {
            if dir[k] > 0.0 {
                let next = self.origin[k] + (i + 1) as f64 * self.cell_m;
                (1, (next - origin[k]) / dir[k], self.cell_m / dir[k])
            } else if dir[k] < 0.0 {
                let next = self.origin[k] + i as f64 * self.cell_m;
                (-1, (next - origin[k]) / dir[k], -self.cell_m / dir[k])
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let ((sx, mut tx, dtx), (sy, mut ty, dty)) = (axis(0, ix), axis(1, iy));
        let mut best = f64::INFINITY;
        let mut entered = 0.0;
        while entered <= max_m.min(best) {
            if (0..self.nx as i64).contains(&ix) && (0..self.ny as i64).contains(&iy) {
                let c = iy as usize * self.nx + ix as usize;
                for &b in &self.items[self.cell_start[c] as usize..self.cell_start[c + 1] as usize] {
                    let b = &self.boxes[b as usize];
                    if b.height_m > z_m
                        && let Some(t) = ray_wall(origin, dir, b)
                    {
                        best = best.min(t);
                    }
                }
            }
            if tx < ty {
                (entered, tx, ix) = (tx, tx + dtx, ix + sx);
            } else {
                (entered, ty, iy) = (ty, ty + dty, iy + sy);
            }
            if !entered.is_finite() {
                break;
            }
        }
        (best <= max_m).then_some(best)
    }

    /// Indices of the boxes that a point at (x, y) may touch.
    #[inline]
    pub fn near(&self, x: f64, y: f64) -> &[u32] {
        if self.nx == 0 {
            return &[];
        }
        let fx = (x - self.origin[0]) / self.cell_m;
        let fy = (y - self.origin[1]) / self.cell_m;
        if !(fx >= 0.0 && fy >= 0.0) {
            return &[];
        }
        let (ix, iy) = (fx as usize, fy as usize);
        if ix >= self.nx || iy >= self.ny {
            return &[];
        }
        let c = iy * self.nx + ix;
        &self.items[self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
    }
}

/// Distance along the ray from `o` in the unit direction `d` to the
/// footprint of `b`, 0 when `o` is inside it.
fn ray_wall(o: [f64; 2], d: [f64; 2], b: &WallBox) -> Option<f64> {
    match b.shape {
        WallShape::Box => ray_box(o, d, b),
        WallShape::Cylinder => {
            let (c, r) = b.disc();
            let (px, py) = (o[0] - c[0], o[1] - c[1]);
            let c0 = px * px + py * py - r * r;
            if c0 <= 0.0 {
                return Some(0.0);
            }
            // |p + t·d|² = r²: t² + 2(p·d)t + c0 = 0, d a unit vector.
            let half_b = px * d[0] + py * d[1];
            let disc = half_b * half_b - c0;
            (disc >= 0.0 && half_b < 0.0).then(|| -half_b - disc.sqrt())
        }
    }
}

/// Distance along the ray from `o` in direction `d` to the box `b` (slab
/// method), 0 when `o` is inside it.
fn ray_box(o: [f64; 2], d: [f64; 2], b: &WallBox) -> Option<f64> {
    let (mut near, mut far) = (0.0f64, f64::INFINITY);
    for k in 0..2 {
        if d[k] == 0.0 {
            if o[k] < b.min[k] || o[k] > b.max[k] {
                return None;
            }
            continue;
        }
        let (t1, t2) = ((b.min[k] - o[k]) / d[k], (b.max[k] - o[k]) / d[k]);
        near = near.max(t1.min(t2));
        far = far.min(t1.max(t2));
    }
    (near <= far).then_some(near)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn a_sphere_touches_a_rock_on_its_side_and_on_its_top() {
        let rock = WallBox::rock([1.0, 2.0], 0.3, 0.5);
        // Beside it, 0.05 m into the side, along −x.
        let (n, depth) = rock.sphere_contact(&Vec3::new(0.6, 2.0, 0.2), 0.15).unwrap();
        assert!((n - Vec3::new(-1.0, 0.0, 0.0)).norm() < 1e-12 && (depth - 0.05).abs() < 1e-12, "{n} {depth}");
        // Above its centre, 0.02 m into the top.
        let (n, depth) = rock.sphere_contact(&Vec3::new(1.0, 2.0, 0.63), 0.15).unwrap();
        assert!((n - Vec3::z()).norm() < 1e-12 && (depth - 0.02).abs() < 1e-12, "{n} {depth}");
        // Off the rim diagonally: the normal points from the rim's edge.
        let (n, _) = rock.sphere_contact(&Vec3::new(1.35, 2.0, 0.55), 0.1).unwrap();
        assert!(n.x > 0.0 && n.z > 0.0 && (n.norm() - 1.0).abs() < 1e-12);
        // Its bounding box's corner is outside the rock.
        assert!(rock.sphere_contact(&Vec3::new(0.75, 1.75, 0.2), 0.05).is_none());
        assert!(!rock.covers(0.72, 1.72) && rock.covers(1.2, 2.1));
        // A centre inside is pushed out through the nearer of side and top.
        let (n, depth) = rock.sphere_contact(&Vec3::new(1.25, 2.0, 0.1), 0.1).unwrap();
        assert!((n - Vec3::x()).norm() < 1e-12 && (depth - 0.15).abs() < 1e-12, "{n} {depth}");
    }

    #[test]
    fn a_ray_meets_a_rock_where_the_circle_says() {
        let rock = WallBox::rock([3.0, 0.0], 0.5, 1.0);
        assert!((ray_wall([0.0, 0.0], [1.0, 0.0], &rock).unwrap() - 2.5).abs() < 1e-12);
        assert!((ray_wall([0.0, 0.3], [1.0, 0.0], &rock).unwrap() - (3.0 - 0.4)).abs() < 1e-12);
        assert_eq!(ray_wall([0.0, 0.6], [1.0, 0.0], &rock), None);
        assert_eq!(ray_wall([5.0, 0.0], [1.0, 0.0], &rock), None, "behind the ray");
        assert_eq!(ray_wall([3.1, 0.1], [0.0, 1.0], &rock), Some(0.0), "from inside");
    }
}
