//! How many random polygons get a fence design: `N` star-shaped polygons of 8 to 20
//! vertices (angles uniform, radii 20..40 mm, seeded), each designed on a belt 12 part
//! diameters wide with the defaults (40 simulated passes each), counted by outcome.
//!
//! ```sh
//! cargo run --release --example fence_rate -- 200 7
//! ```

use std::collections::BTreeMap;

use pushplan::fences::{design, diameter, Belt, DesignOptions, FenceError};
use pushplan::geometry::Part;
use pushplan::{Tolerances, Vec2};
use rand::{Rng, SeedableRng};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(7);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let tol = Tolerances::default();
    let opts = DesignOptions {
        sim_passes: 40,
        ..DesignOptions::default()
    };
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut fences: BTreeMap<usize, usize> = BTreeMap::new();
    let mut tried = 0;
    while tried < n {
        let m = rng.random_range(8..=20);
        let mut a: Vec<f64> = (0..m).map(|_| rng.random_range(0.0..1.0)).collect();
        a.sort_by(f64::total_cmp);
        let v: Vec<Vec2> = a
            .iter()
            .map(|t| {
                let r = rng.random_range(20.0..40.0);
                let t = t * std::f64::consts::TAU;
                Vec2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        let Ok(p) = Part::new("random", "mm", v, None, &tol) else {
            continue;
        };
        tried += 1;
        let belt = Belt::new(12.0 * diameter(&p));
        let key = match design(&p, &belt, &opts) {
            Ok(d) => {
                *fences.entry(d.fences.len()).or_default() += 1;
                "design".to_string()
            }
            Err(FenceError::Infeasible { reason }) => {
                let why = if reason.contains("knife edge") {
                    "refused: knife edge"
                } else if reason.contains("smallest belt width") || reason.contains("no belt width")
                {
                    "refused: belt too narrow"
                } else if reason.contains("would catch") {
                    "refused: a corner catches"
                } else if reason.contains("no tail keeps") {
                    "refused: no tail"
                } else {
                    "refused: no sequence"
                };
                why.to_string()
            }
            Err(e) => format!("error: {e}"),
        };
        *outcomes.entry(key).or_default() += 1;
    }
    println!("{tried} random polygons of 8 to 20 vertices (seed {seed}), belts 12 diameters wide:");
    for (k, c) in &outcomes {
        println!("  {k}: {c} ({:.1} %)", 100.0 * *c as f64 / tried as f64);
    }
    println!("  designs by number of fences: {fences:?}");
}
