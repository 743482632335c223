//! The leaves of a file's JSON form, for the tests that change one field at a time
//! (`verify_fence_fields.rs`, `verify_plan_leaves.rs`).

use serde_json::Value;

/// Every leaf of `v` with its path (`a.b[2].c`), arrays longer than 6 sampled at their
/// first, middle and last entries.
pub fn leaves(v: &Value, path: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, p, out);
            }
        }
        Value::Array(a) => {
            let n = a.len();
            let picks: Vec<usize> = if n > 6 {
                vec![0, n / 2, n - 1]
            } else {
                (0..n).collect()
            };
            for i in picks {
                leaves(&a[i], format!("{path}[{i}]"), out);
            }
        }
        Value::Null => {}
        _ => out.push(path),
    }
}

/// The leaf at `path`, mutable.
pub fn at<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    let mut cur = v;
    for part in path.split('.') {
        let (name, idx) = match part.find('[') {
            Some(i) => (&part[..i], Some(&part[i..])),
            None => (part, None),
        };
        cur = &mut cur[name];
        if let Some(idx) = idx {
            for i in idx.split(['[', ']']).filter(|s| !s.is_empty()) {
                cur = &mut cur[i.parse::<usize>().unwrap()];
            }
        }
    }
    cur
}

/// The leaf changed: numbers by 1 % and a little (integers by one), strings and rails to
/// another value, flags flipped.
pub fn tamper(v: &mut Value) {
    *v = match v.take() {
        Value::Bool(b) => Value::Bool(!b),
        Value::Number(n) if n.is_u64() => Value::from(n.as_u64().unwrap() + 1),
        Value::Number(n) => {
            let x = n.as_f64().unwrap();
            Value::from(x * 1.01 + 0.01)
        }
        Value::String(s) if s == "Left" => Value::String("Right".into()),
        Value::String(s) if s == "Right" => Value::String("Left".into()),
        Value::String(s) => Value::String(format!("{s}x")),
        other => other,
    };
}

/// Whether mismatch field `field` names the leaf at `path` (the same, or a prefix of it
/// at a `.` or `[`).
pub fn names(field: &str, path: &str) -> bool {
    path == field
        || path
            .strip_prefix(field)
            .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}
