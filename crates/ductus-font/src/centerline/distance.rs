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
    let far = (w + h) as u32;
    let mut g = vec![0u32; w * h];
    let mut near = vec![0u32; w * h];
    for i in 0..w {
        let (mut run, mut row) = (far, 0);
        for j in 0..h {
            let p = j * w + i;
            (run, row) = if mask[p] == 0 {
                (0, j as u32)
            } else {
                (run.saturating_add(1), row)
            };
            g[p] = run;
            near[p] = row;
        }
        let (mut run, mut row) = (far, (h - 1) as u32);
        for j in (0..h).rev() {
            let p = j * w + i;
            (run, row) = if mask[p] == 0 {
                (0, j as u32)
            } else {
                (run.saturating_add(1), row)
            };
            if run < g[p] {
                g[p] = run;
                near[p] = row;
            }
        }
    }
    // Row pass: lower envelope of parabolas.
    let mut out = vec![0u32; w * h];
    let mut feature: Vec<u32> = (0..(w * h) as u32).collect();
    let mut f = vec![0.0f64; w];
    let mut v = vec![0usize; w];
    let mut z = vec![0.0f64; w + 1];
    for j in 0..h {
        let row = j * w..(j + 1) * w;
        if mask[row.clone()].iter().all(|&m| m == 0) {
            continue;
        }
        for (fi, &gi) in f.iter_mut().zip(&g[row]) {
            *fi = f64::from(gi) * f64::from(gi);
        }
        lower_envelope(&f, &mut v, &mut z);
        let mut k = 0;
        for q in 0..w {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let dx = q as f64 - v[k] as f64;
            out[j * w + q] = (dx * dx + f[v[k]]).min(f64::from(u32::MAX)) as u32;
            feature[j * w + q] = near[j * w + v[k]] * w as u32 + v[k] as u32;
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
