//! Tests of the shake: radii kept, nothing overlapping, nothing outside, the same bytes for
//! the same seed, an overlap never made worse, and a density gradient evened out.

use super::*;
use crate::domain::{Box2, Domain2};
use crate::domain3::{Box3, Sphere3};
use crate::field::{DiscreteField2, Field3, PeriodicField};
use crate::progress::NoProgress;
use crate::rng_from_seed;
use crate::DVec2;

/// Disks of radius 0.3 on a square lattice in `[0, 24] x [0, 12]`: spacing 0.72 left of
/// `x = 12`, 1.0 right of it (solid fraction 0.55 against 0.28).
fn graded() -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut x = Vec::new();
    for (lo, hi, h) in [(0.0, 12.0, 0.72), (12.0, 24.0, 1.0)] {
        let (nx, ny) = (((hi - lo) / h) as usize, (12.0 / h) as usize);
        for i in 0..nx {
            for j in 0..ny {
                x.push([lo + h * (i as f64 + 0.5), h * (j as f64 + 0.5)]);
            }
        }
    }
    let r = vec![0.3; x.len()];
    (x, r)
}

/// Solid fraction of the left and the right half, by centre.
fn halves(x: &[[f64; 2]], r: &[f64]) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    for (p, &r) in x.iter().zip(r) {
        let s = std::f64::consts::PI * r * r;
        if p[0] < 12.0 {
            a += s;
        } else {
            b += s;
        }
    }
    (a / 144.0, b / 144.0)
}

fn min_gap<const D: usize>(x: &[[f64; D]], r: &[f64], cell: &crate::spatial::Periodicity<D>) -> f64 {
    let mut g = f64::INFINITY;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            g = g.min(cell.distance(&x[i], &x[j]) - r[i] - r[j]);
        }
    }
    g
}

fn params(sweeps: u32) -> ShakeParams {
    ShakeParams { sweeps, ..ShakeParams::default() }
}

#[test]
fn a_box_keeps_radii_apart_and_inside() {
    let (mut x, r) = graded();
    let domain = Box2::new(DVec2::ZERO, DVec2::new(24.0, 12.0)).unwrap();
    let field = DiscreteField2::new(&domain, 16);
    let before = r.clone();
    let s = shake(&mut x, &r, &field, &params(60), &mut rng_from_seed(3), &NoProgress);
    assert_eq!(r, before);
    assert_eq!(s.sweeps, 60);
    assert!(s.accepted > 0 && s.accepted < s.moves, "{s:?}");
    assert!(min_gap(&x, &r, &field.periodicity()) >= 0.0);
    for (p, &r) in x.iter().zip(&r) {
        assert!(domain.signed_distance(DVec2::new(p[0], p[1])) >= r, "{p:?} crosses the wall");
    }
    assert!(s.rms_displacement > 0.1, "{s:?}");
}

/// The left half's solid fraction less the right half's after `sweeps` sweeps, with or
/// without the drift.
fn gradient_after(sweeps: u32, drift: f64) -> f64 {
    let (mut x, r) = graded();
    let domain = Box2::new(DVec2::ZERO, DVec2::new(24.0, 12.0)).unwrap();
    let field = DiscreteField2::new(&domain, 16);
    let p = ShakeParams { sweeps, drift, ..ShakeParams::default() };
    shake(&mut x, &r, &field, &p, &mut rng_from_seed(5), &NoProgress);
    assert!(min_gap(&x, &r, &field.periodicity()) >= 0.0);
    let (a, b) = halves(&x, &r);
    a - b
}

#[test]
fn a_density_gradient_is_evened_out() {
    let (x, r) = graded();
    let (a0, b0) = halves(&x, &r);
    assert!(a0 - b0 > 0.2, "{a0} {b0}");
    // random moves alone even it out slowly; the drift within a hundred sweeps or so
    let plain = gradient_after(150, 0.0);
    let drift = gradient_after(150, ShakeParams::default().drift);
    assert!(plain > 0.5 * (a0 - b0), "{plain}");
    assert!(drift.abs() < 0.2 * (a0 - b0), "{drift} against {plain} without the drift");
}

#[test]
fn a_cancelled_shake_stops_after_the_sweep() {
    struct After(std::sync::atomic::AtomicU64);
    impl Progress for After {
        fn update(&self, _: &str, done: u64, _: u64) {
            self.0.store(done, std::sync::atomic::Ordering::Relaxed);
        }
        fn cancelled(&self) -> bool {
            self.0.load(std::sync::atomic::Ordering::Relaxed) >= 3
        }
    }
    let (mut x, r) = graded();
    let domain = Box2::new(DVec2::ZERO, DVec2::new(24.0, 12.0)).unwrap();
    let field = DiscreteField2::new(&domain, 16);
    let s = shake(&mut x, &r, &field, &params(50), &mut rng_from_seed(1), &After(Default::default()));
    assert_eq!(s.sweeps, 3);
}

#[test]
fn the_same_seed_gives_the_same_bytes() {
    let (x0, r) = graded();
    let domain = Box2::new(DVec2::ZERO, DVec2::new(24.0, 12.0)).unwrap();
    let field = DiscreteField2::new(&domain, 16);
    let run = |seed| {
        let mut x = x0.clone();
        let s = shake(&mut x, &r, &field, &params(20), &mut rng_from_seed(seed), &NoProgress);
        (x, s)
    };
    let (a, sa) = run(9);
    let (b, sb) = run(9);
    let (c, _) = run(10);
    assert_eq!(sa, sb);
    assert!(a.iter().zip(&b).all(|(p, q)| p[0].to_bits() == q[0].to_bits() && p[1].to_bits() == q[1].to_bits()));
    assert_ne!(a, c);
}

#[test]
fn a_periodic_cell_wraps_by_the_minimum_image() {
    // spheres on a cubic lattice filling the cell: the pairs across the faces are as near
    // as the inner ones, and moves cross the faces
    let cell = PeriodicField::new([0.0; 3], [2.0; 3]).unwrap();
    let h = 0.25;
    let mut x = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            for k in 0..8 {
                x.push([h * (i as f64 + 0.5), h * (j as f64 + 0.5), h * (k as f64 + 0.5)]);
            }
        }
    }
    let r = vec![0.11; x.len()];
    let s = shake(&mut x, &r, &cell, &params(40), &mut rng_from_seed(1), &NoProgress);
    assert!(s.rebuilds > 1, "{s:?}");
    assert!(x.iter().all(|p| p.iter().all(|&c| (0.0..2.0).contains(&c))));
    assert!(min_gap(&x, &r, &cell.periodicity()) >= 0.0);
    assert_eq!(s.wall_checks, 0);
}

#[test]
fn a_sphere_keeps_its_spheres_inside() {
    let ball = Sphere3::new([0.0; 3], 1.0).unwrap();
    let field = Field3(&ball);
    let mut x = Vec::new();
    for i in -4i32..=4 {
        for j in -4i32..=4 {
            for k in -4i32..=4 {
                let p = [0.2 * i as f64, 0.2 * j as f64, 0.2 * k as f64];
                if crate::vector::norm(&p) <= 0.91 {
                    x.push(p);
                }
            }
        }
    }
    let r = vec![0.09; x.len()];
    let s = shake(&mut x, &r, &field, &params(50), &mut rng_from_seed(2), &NoProgress);
    assert!(s.wall_checks > 0, "{s:?}");
    assert!(x.iter().all(|p| crate::vector::norm(p) + 0.09 <= 1.0));
    assert!(min_gap(&x, &r, &field.periodicity()) >= 0.0);
}

#[test]
fn an_overlap_or_a_crossing_is_never_made_worse() {
    // two spheres overlapping in a box, one of them across the wall
    let cube = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let field = Field3(&cube);
    let mut x = vec![[0.5, 0.5, 0.5], [0.5, 0.5, 0.62], [0.05, 0.5, 0.5]];
    let r = vec![0.1, 0.1, 0.1];
    let (gap0, wall0) = (0.12 - 0.2, 0.05 - 0.1);
    shake(&mut x, &r, &field, &params(200), &mut rng_from_seed(4), &NoProgress);
    let gap = crate::vector::norm(&sub(&x[0], &x[1])) - 0.2;
    assert!(gap >= gap0);
    assert!(x[2][0] - 0.1 >= wall0);
}

#[test]
fn nothing_to_do_is_done_at_once() {
    let cube = Box3::new([0.0; 3], [1.0; 3]).unwrap();
    let mut none: Vec<[f64; 3]> = Vec::new();
    let s = shake(&mut none, &[], &Field3(&cube), &params(10), &mut rng_from_seed(1), &NoProgress);
    assert_eq!(s.sweeps, 0);
    let mut one = vec![[0.5; 3]];
    let s = shake(&mut one, &[0.1], &Field3(&cube), &params(0), &mut rng_from_seed(1), &NoProgress);
    assert_eq!((s.sweeps, one[0]), (0, [0.5; 3]));
}
