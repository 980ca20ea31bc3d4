//! The exact rectangular linear sum assignment solver: shortest augmenting paths with dual
//! variables (Jonker & Volgenant 1987; the rectangular form of Crouse 2016, as in scipy),
//! O(n^3). Square problems first get Jonker-Volgenant's column reduction, reduction transfer
//! and two rounds of augmenting row reduction, which assign most rows cheaply; the rows
//! left are augmented one by one.
//!
//! Ties are broken by index (a lower column wins an equal reduced cost, an unassigned column
//! wins an equal path length), so the answer is a pure function of the matrix.

use crate::error::{Error, Result};
use crate::matrix::Matrix;
use crate::range::{Range, check_all};

const NONE: u32 = u32::MAX;

/// At most this many times n rounds per augmenting row reduction pass (see its use).
const ROW_REDUCTION_ROUNDS: usize = 4;

/// Per-column state of the augmenting-path search, kept together so the inner loop touches
/// one cache line per column.
#[derive(Debug, Clone, Copy)]
struct Column {
    /// Dual variable v_j.
    v: f64,
    /// Length of the shortest alternating path found so far that ends in this column.
    shortest: f64,
    /// The row that precedes this column on that path.
    path: u32,
    /// The row this column is assigned to, or `NONE`.
    row: u32,
}

/// A reusable solver for the linear sum assignment problem: it keeps its work buffers, so
/// repeated solves (a team reassigned at 60 Hz) do not allocate beyond the answer.
#[derive(Debug, Clone, Default)]
pub struct Solver {
    /// The matrix as solved (transposed so rows <= cols, negated when maximising).
    costs: Vec<f64>,
    work: Work,
}

#[derive(Debug, Clone, Default)]
struct Work {
    columns: Vec<Column>,
    /// Dual variable u_i per row.
    u: Vec<f64>,
    /// The column each row is assigned to, or `NONE`.
    col4row: Vec<u32>,
    remaining: Vec<u32>,
    scanned_rows: Vec<u32>,
    scanned_cols: Vec<u32>,
    free_rows: Vec<u32>,
    matches: Vec<u32>,
    argmin: Vec<u32>,
}

impl Solver {
    /// A solver with empty buffers; they grow to the largest problem solved.
    pub fn new() -> Self {
        Self::default()
    }

    /// The assignment of rows to columns with the least total cost: `min(rows, cols)`
    /// pairs `(row, col)`, sorted by row, no row or column used twice.
    pub fn minimize(&mut self, costs: &Matrix) -> Result<Vec<(usize, usize)>> {
        self.solve(costs, false)
    }

    /// The assignment of rows to columns with the greatest total, as [`Solver::minimize`].
    pub fn maximize(&mut self, benefits: &Matrix) -> Result<Vec<(usize, usize)>> {
        self.solve(benefits, true)
    }

    fn solve(&mut self, matrix: &Matrix, maximize: bool) -> Result<Vec<(usize, usize)>> {
        let (rows, cols) = (matrix.rows(), matrix.cols());
        if rows == 0 || cols == 0 {
            return Ok(Vec::new());
        }
        if rows.max(cols) >= NONE as usize {
            return Err(Error::OutOfRange {
                place: "assignment matrix size".to_owned(),
                value: rows.max(cols) as f64,
                limit: f64::from(NONE - 1),
            });
        }
        check_all(matrix.as_slice(), Range::Solvable, |_| {
            "assignment matrix entry".to_owned()
        })?;
        let transposed = rows > cols;
        let (nr, nc) = if transposed {
            (cols, rows)
        } else {
            (rows, cols)
        };
        let sign = if maximize { -1.0 } else { 1.0 };
        let costs: &[f64] = if !transposed && !maximize {
            matrix.as_slice()
        } else {
            self.costs.clear();
            if transposed {
                for j in 0..cols {
                    self.costs
                        .extend((0..rows).map(|i| sign * matrix.get(i, j)));
                }
            } else {
                self.costs
                    .extend(matrix.as_slice().iter().map(|x| sign * x));
            }
            &self.costs
        };
        let work = &mut self.work;
        work.solve(nr, nc, costs);
        let pairs = if transposed {
            (work.columns.iter().enumerate())
                .filter(|(_, column)| column.row != NONE)
                .map(|(j, column)| (j, column.row as usize))
                .collect()
        } else {
            (work.col4row.iter().enumerate())
                .map(|(i, &j)| (i, j as usize))
                .collect()
        };
        Ok(pairs)
    }
}

/// The optimal assignment of a cost (or, with `maximize`, benefit) matrix, as scipy's
/// `linear_sum_assignment`; a fresh [`Solver`] each call.
pub fn linear_sum_assignment(matrix: &Matrix, maximize: bool) -> Result<Vec<(usize, usize)>> {
    Solver::new().solve(matrix, maximize)
}

impl Work {
    /// Solves the `nr x nc` problem in `costs` (row-major), `nr <= nc`; afterwards every
    /// row has a column in `col4row`.
    fn solve(&mut self, nr: usize, nc: usize, costs: &[f64]) {
        debug_assert!(nr <= nc && costs.len() == nr * nc);
        self.columns.clear();
        let unassigned = Column {
            v: 0.0,
            shortest: f64::INFINITY,
            path: NONE,
            row: NONE,
        };
        self.columns.resize(nc, unassigned);
        self.u.clear();
        self.u.resize(nr, 0.0);
        self.col4row.clear();
        self.col4row.resize(nr, NONE);
        self.free_rows.clear();
        // The initial reductions move column duals away from 0, which optimality forbids
        // for columns left unassigned, so they are only for square problems.
        if nr == nc && nr > 1 {
            self.reduce(nr, costs);
            for _ in 0..2 {
                self.augmenting_row_reduction(nr, costs);
            }
            for i in 0..nr {
                let j = self.col4row[i];
                if j != NONE {
                    let j = j as usize;
                    self.u[i] = costs[i * nc + j] - self.columns[j].v;
                }
            }
        } else {
            self.free_rows.extend(0..nr as u32);
        }
        let free_rows = std::mem::take(&mut self.free_rows);
        for &row in &free_rows {
            self.augment(nc, costs, row);
        }
        self.free_rows = free_rows;
    }

    /// Column reduction (v_j = min_i c_ij, each column given to its minimum row when that
    /// row is still free) and reduction transfer; fills `free_rows`. Afterwards every
    /// assigned row's column is a minimum of its row's reduced costs `c_ij - v_j`.
    fn reduce(&mut self, n: usize, costs: &[f64]) {
        self.argmin.clear();
        self.argmin.resize(n, 0);
        for (column, &c) in self.columns.iter_mut().zip(&costs[..n]) {
            column.v = c;
        }
        for i in 1..n {
            let row = &costs[i * n..(i + 1) * n];
            for ((column, argmin), &c) in self.columns.iter_mut().zip(&mut self.argmin).zip(row) {
                if c < column.v {
                    column.v = c;
                    *argmin = i as u32;
                }
            }
        }
        self.matches.clear();
        self.matches.resize(n, 0);
        for j in (0..n).rev() {
            let i = self.argmin[j] as usize;
            if self.matches[i] == 0 {
                self.col4row[i] = j as u32;
                self.columns[j].row = i as u32;
            }
            self.matches[i] += 1;
        }
        for i in 0..n {
            match self.matches[i] {
                0 => self.free_rows.push(i as u32),
                1 => {
                    let j1 = self.col4row[i] as usize;
                    let row = &costs[i * n..(i + 1) * n];
                    let mut least = f64::INFINITY;
                    for (j, (column, &c)) in self.columns.iter().zip(row).enumerate() {
                        if j != j1 && c - column.v < least {
                            least = c - column.v;
                        }
                    }
                    self.columns[j1].v -= least;
                }
                _ => {}
            }
        }
    }

    /// One round of augmenting row reduction over `free_rows` (an auction-like step: a free
    /// row takes the column of its least reduced cost, lowering that column's dual to its
    /// second least, and the row it displaces becomes free). Keeps the invariant of
    /// [`Work::reduce`]; `free_rows` ends holding the rows still free.
    fn augmenting_row_reduction(&mut self, n: usize, costs: &[f64]) {
        let free = &mut self.free_rows;
        let n_free = free.len();
        let (mut current, mut new_free, mut rounds) = (0usize, 0usize, 0usize);
        while current < n_free {
            rounds += 1;
            let i = free[current] as usize;
            current += 1;
            let row = &costs[i * n..(i + 1) * n];
            let (mut u1, mut j1) = (row[0] - self.columns[0].v, 0usize);
            let (mut u2, mut j2) = (f64::INFINITY, usize::MAX);
            for (j, (column, &c)) in self.columns.iter().zip(row).enumerate().skip(1) {
                let h = c - column.v;
                if h < u2 {
                    if h >= u1 {
                        u2 = h;
                        j2 = j;
                    } else {
                        u2 = u1;
                        u1 = h;
                        j2 = j1;
                        j1 = j;
                    }
                }
            }
            let mut i0 = self.columns[j1].row;
            let lowered = self.columns[j1].v - (u2 - u1);
            let lowers = lowered < self.columns[j1].v;
            // The bound stops long chains of tiny dual decrements; rows then wait for the
            // augmenting phase instead. With Jonker-Volgenant's own bound (current * n) the
            // reduction ran 57 ms on a random 1000 x 1000 matrix; capped at 4n rounds it
            // leaves about 10 rows free and the whole solve takes about 14 ms.
            if rounds < current.min(ROW_REDUCTION_ROUNDS) * n {
                if lowers {
                    self.columns[j1].v = lowered;
                } else if i0 != NONE && j2 != usize::MAX {
                    j1 = j2;
                    i0 = self.columns[j2].row;
                }
                if i0 != NONE {
                    if lowers {
                        current -= 1;
                        free[current] = i0;
                    } else {
                        free[new_free] = i0;
                        new_free += 1;
                    }
                }
            } else if i0 != NONE {
                free[new_free] = i0;
                new_free += 1;
            }
            if i0 != NONE {
                self.col4row[i0 as usize] = NONE;
            }
            self.col4row[i] = j1 as u32;
            self.columns[j1].row = i as u32;
        }
        free.truncate(new_free);
    }

    /// Assigns the free row `start` along a shortest augmenting path (Dijkstra on reduced
    /// costs) and updates the duals so reduced costs stay >= 0 and 0 on assigned pairs.
    fn augment(&mut self, nc: usize, costs: &[f64], start: u32) {
        self.remaining.clear();
        self.remaining.extend((0..nc as u32).rev());
        self.scanned_rows.clear();
        self.scanned_cols.clear();
        for column in &mut self.columns {
            column.shortest = f64::INFINITY;
        }
        let mut min_val = 0.0;
        let mut i = start;
        let sink = loop {
            self.scanned_rows.push(i);
            let row = &costs[i as usize * nc..(i as usize + 1) * nc];
            let base = min_val - self.u[i as usize];
            let mut lowest = f64::INFINITY;
            let mut index = 0;
            for (it, &j) in self.remaining.iter().enumerate() {
                let column = &mut self.columns[j as usize];
                let r = base + row[j as usize] - column.v;
                if r < column.shortest {
                    column.path = i;
                    column.shortest = r;
                }
                if column.shortest < lowest || (column.shortest == lowest && column.row == NONE) {
                    lowest = column.shortest;
                    index = it;
                }
            }
            min_val = lowest;
            let j = self.remaining.swap_remove(index);
            self.scanned_cols.push(j);
            let owner = self.columns[j as usize].row;
            if owner == NONE {
                break j;
            }
            i = owner;
        };
        self.u[start as usize] += min_val;
        for &i in &self.scanned_rows[1..] {
            let j = self.col4row[i as usize] as usize;
            self.u[i as usize] += min_val - self.columns[j].shortest;
        }
        for &j in &self.scanned_cols {
            let column = &mut self.columns[j as usize];
            column.v -= min_val - column.shortest;
        }
        let mut j = sink;
        loop {
            let i = self.columns[j as usize].path;
            self.columns[j as usize].row = i;
            let previous = std::mem::replace(&mut self.col4row[i as usize], j);
            if i == start {
                break;
            }
            j = previous;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(rows: &[Vec<f64>], maximize: bool) -> Vec<(usize, usize)> {
        linear_sum_assignment(&Matrix::from_rows(rows, "test").unwrap(), maximize).unwrap()
    }

    #[test]
    fn scipy_documentation_example_gives_cost_five() {
        let costs = vec![
            vec![4.0, 1.0, 3.0],
            vec![2.0, 0.0, 5.0],
            vec![3.0, 2.0, 2.0],
        ];
        assert_eq!(solve(&costs, false), vec![(0, 1), (1, 0), (2, 2)]);
    }

    #[test]
    fn wide_and_tall_matrices_use_every_row_or_column_once() {
        let wide = vec![vec![5.0, 1.0, 9.0, 2.0], vec![1.0, 7.0, 8.0, 3.0]];
        assert_eq!(solve(&wide, false), vec![(0, 1), (1, 0)]);
        let tall: Vec<Vec<f64>> = (0..4)
            .map(|j| wide.iter().map(|r| r[j]).collect())
            .collect();
        assert_eq!(solve(&tall, false), vec![(0, 1), (1, 0)]);
    }

    #[test]
    fn empty_matrix_gives_empty_assignment() {
        assert!(solve(&[] as &[Vec<f64>], false).is_empty());
    }

    #[test]
    fn huge_entries_are_refused_not_overflowed() {
        let error = linear_sum_assignment(&Matrix::filled(2, 2, 1e200).unwrap(), false);
        assert!(matches!(error, Err(Error::OutOfRange { .. })));
    }
}
