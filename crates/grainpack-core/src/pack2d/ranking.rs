//! Ranking of candidate positions (seed thesis, section 4.2): distance to first (DF),
//! inside a polygon (IN), number of new polygons (NP), size of the largest new polygon (PS).

use super::params::Ranking;
use crate::geometry::DVec2;
use crate::mesh::InsertPreview;
use smallvec::SmallVec;

/// Width of the DF bands of [`Ranking::Mesh`], relative to the new radius.
pub const DF_BAND_REL: f64 = 0.05;

/// A valid position for a new disk.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    pub p: DVec2,
    /// Contacts on the host face; the current front first, the partner second.
    pub contacts: SmallVec<[u32; 8]>,
    /// Distance to the first particle.
    pub df: f64,
    pub preview: InsertPreview,
}

/// Index of the best candidate under `ranking`; `c` is not empty.
///
/// Keys are compared left to right (smaller is better): DF `(df)`; inside candidates
/// `(-NP, df)`; [`Ranking::Thesis`] outside `(PS, -NP, df)`; [`Ranking::Mesh`] outside
/// `(-NP, DF band, PS, df)`.
pub(crate) fn best(c: &[Candidate], ranking: Ranking, r_new: f64) -> usize {
    let np = |a: &Candidate| u64::MAX - a.preview.new_polygons as u64;
    let ps = |a: &Candidate| a.preview.max_sides as u64;
    match ranking {
        Ranking::Df => argmin_by_key(c, |_| true, |a| (0, 0, 0, a.df)),
        Ranking::Mesh | Ranking::Thesis => {
            if c.iter().any(|x| x.preview.inside()) {
                return argmin_by_key(c, |a| a.preview.inside(), |a| (np(a), 0, 0, a.df));
            }
            if ranking == Ranking::Thesis {
                return argmin_by_key(c, |_| true, |a| (ps(a), np(a), 0, a.df));
            }
            let df_min = c.iter().map(|x| x.df).fold(f64::INFINITY, f64::min);
            let band = DF_BAND_REL * r_new;
            argmin_by_key(c, |_| true, |a| (np(a), ((a.df - df_min) / band).floor() as u64, ps(a), a.df))
        }
    }
}

fn argmin_by_key(
    c: &[Candidate],
    keep: impl Fn(&Candidate) -> bool,
    key: impl Fn(&Candidate) -> (u64, u64, u64, f64),
) -> usize {
    let mut best: Option<(usize, (u64, u64, u64, f64))> = None;
    for (i, a) in c.iter().enumerate() {
        if !keep(a) {
            continue;
        }
        let k = key(a);
        match &best {
            // keep the first of equals (and of incomparable keys)
            Some((_, bk)) if k.partial_cmp(bk) != Some(std::cmp::Ordering::Less) => {}
            _ => best = Some((i, k)),
        }
    }
    best.map(|b| b.0).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::OUTER;

    fn cand(df: f64, inside: bool, np: usize, ps: usize) -> Candidate {
        Candidate {
            p: DVec2::ZERO,
            contacts: SmallVec::new(),
            df,
            preview: InsertPreview {
                host: if inside { 0 } else { OUTER },
                contacts: np + 1,
                new_polygons: np,
                max_sides: ps,
            },
        }
    }

    #[test]
    fn df_picks_closest() {
        let c = [cand(2.0, true, 3, 3), cand(1.0, false, 1, 9), cand(1.5, false, 1, 3)];
        assert_eq!(best(&c, Ranking::Df, 1.0), 1);
    }

    #[test]
    fn inside_candidates_win() {
        let c = [cand(1.0, false, 2, 3), cand(5.0, true, 1, 3), cand(6.0, true, 2, 4)];
        assert_eq!(best(&c, Ranking::Mesh, 1.0), 2);
        assert_eq!(best(&c, Ranking::Thesis, 1.0), 2);
    }

    #[test]
    fn thesis_order_prefers_small_polygons() {
        let c = [cand(1.0, false, 1, 5), cand(3.0, false, 1, 3)];
        assert_eq!(best(&c, Ranking::Thesis, 1.0), 1);
        // grainpack's ranking keeps the closer candidate when it is a band away
        assert_eq!(best(&c, Ranking::Mesh, 1.0), 0);
        // ... and uses PS between near-equal distances
        let c = [cand(1.0, false, 1, 5), cand(1.01, false, 1, 3)];
        assert_eq!(best(&c, Ranking::Mesh, 1.0), 1);
        // NP first
        let c = [cand(1.0, false, 1, 3), cand(2.0, false, 2, 4)];
        assert_eq!(best(&c, Ranking::Mesh, 1.0), 1);
    }
}
