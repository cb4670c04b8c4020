//! Stage 2: the exact Euclidean distance transform.
//!
//! Squared distance from every pixel to the nearest outside pixel (0 outside), in two 1-D
//! passes: along each column the distance to the nearest outside pixel of the column (a forward
//! and a backward scan), then along each row the lower envelope of the parabolas
//! `(x − i)² + g(i)²` (Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled Functions",
//! 2012). Exact, linear in the number of pixels. The same passes give the feature transform:
//! which outside pixel is the nearest.

/// The distance map of a raster.
#[derive(Clone, Debug)]
pub(super) struct Distances {
    /// Squared distance (pixels²) from each pixel to the nearest outside pixel.
    pub(super) d2: Vec<u32>,
    /// Index of a nearest outside pixel (the pixel itself outside).
    pub(super) feature: Vec<u32>,
}

/// Squared distances (pixels²) to the nearest outside pixel and which it is; `mask` must have
/// an outside pixel in every row and column (the raster margin).
pub(super) fn squared_distances(mask: &[u8], w: usize, h: usize) -> Distances {
    // Column pass: g = rows to the nearest outside pixel of the column, near = its row.
    // Scanned a row at a time (cache friendly), each column with its own running count.
    let far = (w + h) as u32;
    let mut g = vec![u32::MAX; w * h];
    let mut near = vec![0u32; w * h];
    let mut run = vec![far; w];
    let mut row_of = vec![0u32; w];
    // Down the columns, then up: each pixel keeps the nearer of the two (the first pass always
    // sets it, every count being below `u32::MAX`).
    let mut scan = |rows: &mut dyn Iterator<Item = usize>| {
        run.fill(far);
        for j in rows {
            let row = j * w..(j + 1) * w;
            for (i, (p, &m)) in row.clone().zip(&mask[row]).enumerate() {
                if m == 0 {
                    run[i] = 0;
                    row_of[i] = j as u32;
                } else {
                    run[i] = run[i].saturating_add(1);
                }
                if run[i] < g[p] {
                    g[p] = run[i];
                    near[p] = row_of[i];
                }
            }
        }
    };
    scan(&mut (0..h));
    scan(&mut (0..h).rev());
    // Row pass: lower envelope of parabolas.
    let mut out = vec![0u32; w * h];
    let mut feature: Vec<u32> = (0..(w * h) as u32).collect();
    let mut f = vec![0.0f64; w];
    let mut v = vec![0usize; w];
    let mut z = vec![0.0f64; w + 1];
    for j in 0..h {
        let row = &mask[j * w..(j + 1) * w];
        // Sites beyond the outside pixels just past the row's inside span are further from
        // every inside pixel than those: the envelope needs only the span.
        let (Some(first), Some(last)) = (
            row.iter().position(|&m| m != 0),
            row.iter().rposition(|&m| m != 0),
        ) else {
            continue;
        };
        let (from, to) = (first.saturating_sub(1), (last + 2).min(w));
        let span = &mut f[..to - from];
        for (fi, &gi) in span.iter_mut().zip(&g[j * w + from..j * w + to]) {
            *fi = f64::from(gi) * f64::from(gi);
        }
        lower_envelope(span, &mut v, &mut z);
        let mut k = 0;
        for q in 0..to - from {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let dx = q as f64 - v[k] as f64;
            let p = j * w + from + q;
            out[p] = (dx * dx + span[v[k]]).min(f64::from(u32::MAX)) as u32;
            let site = j * w + from + v[k];
            feature[p] = near[site] * w as u32 + (from + v[k]) as u32;
        }
    }
    Distances { d2: out, feature }
}

/// The parabolas of the lower envelope of `(x − q)² + f[q]`: `v[0..=k]` their apexes, `z[k]`
/// to `z[k + 1]` where each is lowest.
fn lower_envelope(f: &[f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    let key = |q: usize| f[q] + (q as f64) * (q as f64);
    for q in 1..n {
        let mut s = (key(q) - key(v[k])) / (2.0 * (q - v[k]) as f64);
        // z[0] is -inf: the loop stops at k = 0.
        while s <= z[k] {
            k -= 1;
            s = (key(q) - key(v[k])) / (2.0 * (q - v[k]) as f64);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
}
