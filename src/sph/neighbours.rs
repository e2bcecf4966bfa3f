//! Cell-linked list: a uniform grid of cells no smaller than the kernel support, particles
//! sorted by cell (row-major), and the start of each cell in the sorted arrays.
//!
//! Because the order is row-major, the three cells of one row of a particle's 3x3 block are
//! contiguous, so a neighbour search scans three contiguous index ranges.
//!
//! A grid may be periodic in x (a channel without end walls, [`CellGrid::periodic_x`]): the
//! block of a cell in the first or last column then wraps to the other end, and each index
//! range comes with the x offset of its particles' images (`x_j + offset_x` is the image
//! nearest to the block's centre), so every pair separation is the minimum image.

use super::ParticleSet;

/// The geometry of the cell grid.
#[derive(Debug, Clone, PartialEq)]
pub struct CellGrid {
    /// Lower-left corner x, m.
    pub x_min: f64,
    /// Lower-left corner z, m.
    pub z_min: f64,
    /// Cell side (>= the kernel support 2h), m.
    pub cell_m: f64,
    /// Cells along x.
    pub ncx: usize,
    /// Cells along z.
    pub ncz: usize,
    /// Period along x, m (`x_max - x_min`), or 0 when the grid is not periodic.
    pub period_x_m: f64,
}

/// One contiguous index range of a neighbour block and the x offset of its particles' images,
/// m: a neighbour `j` in `[start, end)` is at `x_j + offset_x_m` as seen from the block.
pub type BlockRange = (usize, usize, f64);

impl CellGrid {
    /// A grid covering `[x_min, x_max] x [z_min, z_max]` with cells of at least `support_m`.
    pub fn new(x_min: f64, x_max: f64, z_min: f64, z_max: f64, support_m: f64) -> Self {
        let ncx = (((x_max - x_min) / support_m).floor() as usize).max(1);
        let ncz = (((z_max - z_min) / support_m).floor() as usize).max(1);
        // cells at least as large as the support: stretch to cover the domain exactly
        // (the 1e-9 keeps points on the upper edge inside)
        let cell_m =
            ((x_max - x_min) / ncx as f64).max((z_max - z_min) / ncz as f64) * (1.0 + 1e-9);
        Self {
            x_min,
            z_min,
            cell_m,
            ncx,
            ncz,
            period_x_m: 0.0,
        }
    }

    /// A grid periodic in x with period `x_max - x_min` (square cells of exactly
    /// `(x_max - x_min) / ncx`, at least `support_m`; z is covered up to at least `z_max`).
    /// `None` when fewer than three cells fit across the period (a block would then hold a
    /// column twice).
    pub fn periodic_x(
        x_min: f64,
        x_max: f64,
        z_min: f64,
        z_max: f64,
        support_m: f64,
    ) -> Option<Self> {
        let period = x_max - x_min;
        let ncx = (period / support_m).floor() as usize;
        if period.is_nan() || period <= 0.0 || ncx < 3 {
            return None;
        }
        let cell_m = period / ncx as f64;
        let ncz = (((z_max - z_min) / cell_m) * (1.0 + 1e-9)).ceil().max(1.0) as usize;
        Some(Self {
            x_min,
            z_min,
            cell_m,
            ncx,
            ncz,
            period_x_m: period,
        })
    }

    /// Whether the grid is periodic in x.
    #[inline]
    pub fn is_periodic_x(&self) -> bool {
        self.period_x_m > 0.0
    }

    /// `x` brought into `[x_min, x_max)` on a periodic grid (unchanged otherwise).
    #[inline]
    pub fn wrap_x(&self, x: f64) -> f64 {
        if self.period_x_m > 0.0 {
            let x1 = self.x_min + self.period_x_m;
            if x >= x1 {
                x - self.period_x_m
            } else if x < self.x_min {
                x + self.period_x_m
            } else {
                x
            }
        } else {
            x
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.ncx * self.ncz
    }

    /// The upper x of the domain, m.
    pub fn x_max(&self) -> f64 {
        self.x_min + self.cell_m * self.ncx as f64
    }

    /// The upper z of the domain, m.
    pub fn z_max(&self) -> f64 {
        self.z_min + self.cell_m * self.ncz as f64
    }

    /// Whether a point lies inside the domain (any x on a periodic grid).
    #[inline]
    pub fn contains(&self, x: f64, z: f64) -> bool {
        (self.period_x_m > 0.0 || (x >= self.x_min && x < self.x_max()))
            && z >= self.z_min
            && z < self.z_max()
    }

    /// Cell index of a point (clamped to the grid).
    #[inline]
    pub fn cell_of(&self, x: f64, z: f64) -> u32 {
        let inv = 1.0 / self.cell_m;
        let ix = (((x - self.x_min) * inv) as isize).clamp(0, self.ncx as isize - 1) as usize;
        let iz = (((z - self.z_min) * inv) as isize).clamp(0, self.ncz as isize - 1) as usize;
        (iz * self.ncx + ix) as u32
    }

    /// The contiguous index ranges of the 3x3 block around `cell` in a set whose cell starts
    /// are `starts` (length cells + 1), with their images' x offsets: one range per row, and
    /// on a periodic grid a second range per row for the column that wraps to the other end.
    /// Unused entries are empty.
    #[inline(always)]
    pub fn block(&self, cell: u32, starts: &[u32]) -> [BlockRange; 6] {
        let c = cell as usize;
        let ix = c % self.ncx;
        let iz = c / self.ncx;
        let x0 = ix.saturating_sub(1);
        let x1 = (ix + 1).min(self.ncx - 1);
        // the wrapped column and its offset (periodic grids only)
        let wrap = if self.period_x_m > 0.0 {
            if ix == 0 {
                Some((self.ncx - 1, -self.period_x_m))
            } else if ix == self.ncx - 1 {
                Some((0, self.period_x_m))
            } else {
                None
            }
        } else {
            None
        };
        let mut out = [(0usize, 0usize, 0.0f64); 6];
        for (k, dz) in [-1isize, 0, 1].iter().enumerate() {
            let r = iz as isize + dz;
            if r < 0 || r >= self.ncz as isize {
                continue;
            }
            let row = r as usize * self.ncx;
            out[k] = (
                starts[row + x0] as usize,
                starts[row + x1 + 1] as usize,
                0.0,
            );
            if let Some((wc, off)) = wrap {
                out[3 + k] = (
                    starts[row + wc] as usize,
                    starts[row + wc + 1] as usize,
                    off,
                );
            }
        }
        out
    }
}

/// Scratch for sorting a particle set by cell, reused between steps.
#[derive(Debug, Clone, Default)]
pub struct CellSorter {
    counts: Vec<u32>,
    perm: Vec<u32>,
    tmp_f: Vec<f64>,
    tmp_u: Vec<u32>,
}

impl CellSorter {
    /// Bin `set` into `grid` (first wrapping x into the period on a periodic grid), reorder it by cell (stable counting sort, row-major cell order)
    /// and fill `starts` (length cells + 1) with the first index of each cell.
    pub fn sort(&mut self, grid: &CellGrid, set: &mut ParticleSet, starts: &mut Vec<u32>) {
        let nc = grid.cells();
        let n = set.len();
        self.counts.clear();
        self.counts.resize(nc + 1, 0);
        if grid.is_periodic_x() {
            // a particle that left through one end re-enters at the other
            for x in set.x.iter_mut() {
                *x = grid.wrap_x(*x);
            }
        }
        for i in 0..n {
            let c = grid.cell_of(set.x[i], set.z[i]);
            set.cell[i] = c;
            self.counts[c as usize + 1] += 1;
        }
        for c in 0..nc {
            self.counts[c + 1] += self.counts[c];
        }
        starts.clear();
        starts.extend_from_slice(&self.counts);
        self.perm.clear();
        self.perm.resize(n, 0);
        for i in 0..n {
            let c = set.cell[i] as usize;
            let slot = self.counts[c];
            self.perm[slot as usize] = i as u32;
            self.counts[c] += 1;
        }
        set.permute(&self.perm, &mut self.tmp_f, &mut self.tmp_u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_finds_every_neighbour_within_support() {
        // brute force against the cell search on a scattered set
        let grid = CellGrid::new(0.0, 1.0, 0.0, 0.7, 0.1);
        let mut set = ParticleSet::default();
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..500 {
            set.push_fluid(i, rnd(), 0.7 * rnd(), 0.0, 0.0, 1000.0);
        }
        set.finish();
        let mut starts = Vec::new();
        CellSorter::default().sort(&grid, &mut set, &mut starts);
        for c in 0..grid.cells() {
            for i in starts[c] as usize..starts[c + 1] as usize {
                assert_eq!(set.cell[i] as usize, c);
            }
        }
        for i in 0..set.len() {
            let mut found: Vec<u32> = Vec::new();
            for (a, b, _) in grid.block(set.cell[i], &starts) {
                for j in a..b {
                    let r2 = (set.x[i] - set.x[j]).powi(2) + (set.z[i] - set.z[j]).powi(2);
                    if j != i && r2 < 0.01 {
                        found.push(set.id[j]);
                    }
                }
            }
            let mut brute: Vec<u32> = (0..set.len())
                .filter(|&j| {
                    j != i && (set.x[i] - set.x[j]).powi(2) + (set.z[i] - set.z[j]).powi(2) < 0.01
                })
                .map(|j| set.id[j])
                .collect();
            found.sort();
            brute.sort();
            assert_eq!(found, brute);
        }
    }

    #[test]
    fn periodic_block_finds_every_minimum_image_neighbour() {
        // brute force with the minimum image in x on a scattered set in a 1 m period
        let support = 0.1;
        let grid = CellGrid::periodic_x(0.0, 1.0, 0.0, 0.7, support).unwrap();
        assert_eq!(grid.ncx, 10);
        assert!((grid.x_max() - 1.0).abs() < 1e-12 && grid.z_max() >= 0.7);
        let mut set = ParticleSet::default();
        let mut s = 987654321u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..600 {
            // some particles a little outside the period: the sort wraps them in
            set.push_fluid(i, 1.1 * rnd() - 0.05, 0.7 * rnd(), 0.0, 0.0, 1000.0);
        }
        set.finish();
        let mut starts = Vec::new();
        CellSorter::default().sort(&grid, &mut set, &mut starts);
        assert!(set.x.iter().all(|&x| (0.0..1.0).contains(&x)));
        let image_dx = |a: f64, b: f64| {
            let d = a - b;
            d - (d / 1.0).round()
        };
        let mut across = 0;
        for i in 0..set.len() {
            let mut found: Vec<(u32, u64)> = Vec::new();
            for (a, b, ox) in grid.block(set.cell[i], &starts) {
                for j in a..b {
                    let dx = set.x[i] - ox - set.x[j];
                    let r2 = dx * dx + (set.z[i] - set.z[j]).powi(2);
                    if j != i && r2 < support * support {
                        found.push((set.id[j], (dx * 1e9).round() as i64 as u64));
                        if ox != 0.0 {
                            across += 1;
                        }
                    }
                }
            }
            let mut brute: Vec<(u32, u64)> = (0..set.len())
                .filter_map(|j| {
                    let dx = image_dx(set.x[i], set.x[j]);
                    let r2 = dx * dx + (set.z[i] - set.z[j]).powi(2);
                    (j != i && r2 < support * support)
                        .then(|| (set.id[j], (dx * 1e9).round() as i64 as u64))
                })
                .collect();
            found.sort();
            brute.sort();
            assert_eq!(found, brute, "particle {i}");
        }
        assert!(across > 50, "{across} pairs across the seam");
        // fewer than three cells across the period cannot be periodic
        assert!(CellGrid::periodic_x(0.0, 0.25, 0.0, 1.0, 0.1).is_none());
    }
}
