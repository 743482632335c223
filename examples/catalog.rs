//! Writes a synthetic catalog of part files for trying `pushplan batch` at scale:
//!
//! ```text
//! cargo run --release --example catalog -- DIR COUNT [SEED] [MIN_VERTICES] [MAX_VERTICES]
//! ```
//!
//! Part `i` is `DIR/part-<i>.ron`, a random star-shaped polygon
//! (`synthetic_part` of `tests/it/synthetic.rs`) of 8 to 64 vertices by default; the same
//! arguments always give the same files.

use std::process::ExitCode;

#[path = "../tests/it/synthetic.rs"]
mod synthetic;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: catalog DIR COUNT [SEED] [MIN_VERTICES] [MAX_VERTICES]";
    let num = |i: usize, default: u64| -> Result<u64, String> {
        match args.get(i) {
            None => Ok(default),
            Some(s) => s
                .parse()
                .map_err(|_| format!("argument {}: {s:?} is not a whole number; {usage}", i + 1)),
        }
    };
    let run = || -> Result<usize, String> {
        let dir = args.first().ok_or(usage)?;
        let count = num(1, u64::MAX)?;
        if count == u64::MAX {
            return Err(usage.into());
        }
        let seed = num(2, 1)?;
        let (lo, hi) = (num(3, 8)? as usize, num(4, 64)? as usize);
        if lo < 3 || hi < lo {
            return Err(format!(
                "need 3 <= MIN_VERTICES <= MAX_VERTICES, got {lo} and {hi}"
            ));
        }
        synthetic::write_synthetic_catalog(dir.as_ref(), count as usize, seed, lo..=hi)
            .map(|p| p.len())
            .map_err(|e| format!("{dir}: {e}"))
    };
    match run() {
        Ok(n) => {
            println!("wrote {n} part files");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
