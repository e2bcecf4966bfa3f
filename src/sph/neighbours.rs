//! Cell-linked list: a uniform grid of cells no smaller than the kernel support, particles
//! sorted by cell (row-major), and the start of each cell in the sorted arrays.
//!
//! Because the order is row-major, the three cells of one row of a particle's 3x3 block are
//! contiguous, so a neighbour search scans three contiguous index ranges.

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
}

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

    /// Whether a point lies inside the domain.
    #[inline]
    pub fn contains(&self, x: f64, z: f64) -> bool {
        x >= self.x_min && z >= self.z_min && x < self.x_max() && z < self.z_max()
    }

    /// Cell index of a point (clamped to the grid).
    #[inline]
    pub fn cell_of(&self, x: f64, z: f64) -> u32 {
        let inv = 1.0 / self.cell_m;
        let ix = (((x - self.x_min) * inv) as isize).clamp(0, self.ncx as isize - 1) as usize;
        let iz = (((z - self.z_min) * inv) as isize).clamp(0, self.ncz as isize - 1) as usize;
        (iz * self.ncx + ix) as u32
    }

    /// The three contiguous index ranges (one per row) of the 3x3 block around `cell` in a set
    /// whose cell starts are `starts` (length cells + 1).
    #[inline(always)]
    pub fn block(&self, cell: u32, starts: &[u32]) -> [(usize, usize); 3] {
        let c = cell as usize;
        let ix = c % self.ncx;
        let iz = c / self.ncx;
        let x0 = ix.saturating_sub(1);
        let x1 = (ix + 1).min(self.ncx - 1);
        let mut out = [(0usize, 0usize); 3];
        for (k, dz) in [-1isize, 0, 1].iter().enumerate() {
            let r = iz as isize + dz;
            if r < 0 || r >= self.ncz as isize {
                continue;
            }
            let row = r as usize * self.ncx;
            out[k] = (starts[row + x0] as usize, starts[row + x1 + 1] as usize);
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
    /// Bin `set` into `grid`, reorder it by cell (stable counting sort, row-major cell order)
    /// and fill `starts` (length cells + 1) with the first index of each cell.
    pub fn sort(&mut self, grid: &CellGrid, set: &mut ParticleSet, starts: &mut Vec<u32>) {
        let nc = grid.cells();
        let n = set.len();
        self.counts.clear();
        self.counts.resize(nc + 1, 0);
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
            for (a, b) in grid.block(set.cell[i], &starts) {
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
}
