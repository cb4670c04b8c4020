//! Stage 4: the skeleton as a graph of nodes and pixel chains, pruned of spurs, with close
//! junctions merged.

use kurbo::Point;

use super::thin::{CHAIN, config, ring_offsets};
use super::{Budget, CenterlineError, Field, JUNCTION_MERGE_FACTOR};

/// Self-loops shorter than this (pixels) enclose no pixel: thinning leftovers, dropped.
const MIN_LOOP_PX: f64 = 4.0;

/// A line end, a junction or a dot, in pixel coordinates.
#[derive(Clone, Debug)]
pub(super) struct Node {
    /// Where the node is: the most central pixel of the junction, or the middle of a merged
    /// junction.
    pub(super) centre: Point,
    /// Distance from the centre to the outline (pixels): the junction's half width.
    pub(super) radius: f64,
    /// Radius of the junction region (pixels): `radius`, or more for merged junctions.
    pub(super) reach: f64,
    pub(super) alive: bool,
}

/// A chain of skeleton pixels between two nodes.
#[derive(Clone, Debug)]
pub(super) struct Edge {
    /// The nodes at the chain's first and last pixel.
    pub(super) ends: [usize; 2],
    /// Pixel indices, from the node `ends[0]` to the node `ends[1]`, both included.
    pub(super) pixels: Vec<u32>,
    /// Length of the chain in pixels.
    pub(super) length: f64,
    pub(super) alive: bool,
}

/// The skeleton graph.
#[derive(Clone, Debug, Default)]
pub(super) struct Graph {
    pub(super) nodes: Vec<Node>,
    pub(super) edges: Vec<Edge>,
    /// Closed chains without nodes (an 'o'), pixel indices in order, the first not repeated.
    pub(super) cycles: Vec<Vec<u32>>,
}

/// Length of a chain of pixels.
fn chain_length(pixels: &[u32], field: &Field<'_>) -> f64 {
    pixels
        .windows(2)
        .map(|p| (field.centre(p[1]) - field.centre(p[0])).hypot())
        .sum()
}

impl Graph {
    /// The graph of a one-pixel-wide skeleton.
    ///
    /// Pixels with exactly two neighbours that do not touch each other are chain pixels; all
    /// others (ends, junctions, dots, and the odd pixel next to a junction) are node pixels,
    /// and 8-adjacent node pixels form one node.
    pub(super) fn trace(skeleton: &[u8], field: &Field<'_>) -> Graph {
        let w = field.width;
        let offsets = ring_offsets(w);
        let on: Vec<usize> = (0..skeleton.len()).filter(|&p| skeleton[p] != 0).collect();
        let is_chain = |p: usize| CHAIN[usize::from(config(skeleton, p, &offsets))];
        let neighbours = move |p: usize| {
            offsets
                .into_iter()
                .map(move |o| p.wrapping_add_signed(o))
                .filter(|&q| skeleton[q] != 0)
        };

        // Nodes: 8-connected groups of node pixels.
        const NONE: u32 = u32::MAX;
        let mut node_of = vec![NONE; skeleton.len()];
        let mut graph = Graph::default();
        let mut members: Vec<Vec<usize>> = Vec::new();
        for &seed in &on {
            if node_of[seed] != NONE || is_chain(seed) {
                continue;
            }
            let id = graph.nodes.len() as u32;
            let mut group = vec![seed];
            node_of[seed] = id;
            let mut next = 0;
            while next < group.len() {
                let p = group[next];
                next += 1;
                for q in neighbours(p) {
                    if node_of[q] == NONE && !is_chain(q) {
                        node_of[q] = id;
                        group.push(q);
                    }
                }
            }
            let best = group
                .iter()
                .copied()
                .max_by_key(|&p| (field.d2[p], std::cmp::Reverse(p)))
                .unwrap_or(seed);
            let radius = field.radius(best as u32);
            graph.nodes.push(Node {
                centre: field.centre(best as u32),
                radius,
                reach: radius,
                alive: true,
            });
            members.push(group);
        }

        // Edges: walks from node pixels along chain pixels to the next node pixel.
        let mut visited = vec![false; skeleton.len()];
        for (id, group) in members.iter().enumerate() {
            for &p in group {
                for q in neighbours(p) {
                    if visited[q] || !is_chain(q) {
                        continue;
                    }
                    let mut pixels = vec![p as u32, q as u32];
                    visited[q] = true;
                    let (mut prev, mut cur) = (p, q);
                    let end = loop {
                        let Some(next) = neighbours(cur).find(|&r| r != prev) else {
                            break None;
                        };
                        pixels.push(next as u32);
                        if node_of[next] != NONE {
                            break Some(node_of[next] as usize);
                        }
                        if visited[next] {
                            break None;
                        }
                        visited[next] = true;
                        (prev, cur) = (cur, next);
                    };
                    // A walk always ends at a node pixel; anything else is left out.
                    if let Some(end) = end {
                        graph.push_edge([id, end], pixels, field);
                    }
                }
            }
        }

        // Cycles: what is left of the chain pixels.
        for &seed in &on {
            if visited[seed] || !is_chain(seed) {
                continue;
            }
            visited[seed] = true;
            let mut pixels = vec![seed as u32];
            let (mut prev, mut cur) = (seed, seed);
            while let Some(next) = neighbours(cur).find(|&r| r != prev && !visited[r]) {
                visited[next] = true;
                pixels.push(next as u32);
                (prev, cur) = (cur, next);
            }
            if pixels.len() >= 3 {
                graph.cycles.push(pixels);
            }
        }
        graph
    }

    fn push_edge(&mut self, ends: [usize; 2], pixels: Vec<u32>, field: &Field<'_>) {
        let length = chain_length(&pixels, field);
        if ends[0] == ends[1] && length < MIN_LOOP_PX {
            return;
        }
        self.edges.push(Edge {
            ends,
            pixels,
            length,
            alive: true,
        });
    }

    /// The ends of the live edges at each node: `(edge, side)`, side 0 for `ends[0]`.
    pub(super) fn incidence(&self) -> Vec<Vec<(usize, usize)>> {
        let mut ends = vec![Vec::new(); self.nodes.len()];
        for (e, edge) in self.edges.iter().enumerate() {
            if edge.alive {
                ends[edge.ends[0]].push((e, 0));
                ends[edge.ends[1]].push((e, 1));
            }
        }
        ends
    }

    /// Prunes spurs and merges close junctions until nothing changes; every node then has
    /// one edge end (a free end), none (a dot) or at least three (a junction).
    pub(super) fn simplify(
        &mut self,
        field: &Field<'_>,
        spur_factor: f64,
        budget: &Budget,
    ) -> Result<(), CenterlineError> {
        self.dissolve(field);
        // Each round removes an edge or a node, so this ends; the bound is a safeguard.
        for _ in 0..=self.edges.len() + self.nodes.len() {
            budget.spend((self.edges.len() + self.nodes.len()) as u64, "pruning")?;
            let pruned = self.prune_spurs(field, spur_factor);
            self.dissolve(field);
            let merged = self.merge_junctions();
            self.dissolve(field);
            if !pruned && !merged {
                break;
            }
        }
        Ok(())
    }

    /// One round of spur pruning: the branches from a junction to a free end that reach, to
    /// the outline, less than `spur_factor` × the junction's width. All of a junction's spurs
    /// go at once (the two corner branches of a square stroke end), except that when every
    /// branch of a junction is a spur the two longest stay.
    fn prune_spurs(&mut self, field: &Field<'_>, spur_factor: f64) -> bool {
        let ends = self.incidence();
        let mut spurs: Vec<Vec<(usize, f64)>> = vec![Vec::new(); self.nodes.len()];
        for (e, edge) in self.edges.iter().enumerate() {
            let [a, b] = edge.ends;
            if !edge.alive || a == b {
                continue;
            }
            let (tip, junction) = if ends[a].len() == 1 && ends[b].len() >= 3 {
                (edge.pixels[0], b)
            } else if ends[b].len() == 1 && ends[a].len() >= 3 {
                (edge.pixels[edge.pixels.len() - 1], a)
            } else {
                continue;
            };
            let reach = edge.length + field.radius(tip);
            let limit = spur_factor * 2.0 * self.nodes[junction].radius;
            if reach < limit {
                spurs[junction].push((e, reach / limit));
            }
        }
        let mut changed = false;
        for (junction, mut list) in spurs.into_iter().enumerate() {
            if list.is_empty() {
                continue;
            }
            if list.len() >= ends[junction].len() {
                list.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
                list.drain(..2.min(list.len()));
            }
            for (e, _) in list {
                let edge = &mut self.edges[e];
                edge.alive = false;
                let free = if edge.ends[0] == junction {
                    edge.ends[1]
                } else {
                    edge.ends[0]
                };
                self.nodes[free].alive = false;
                changed = true;
            }
        }
        changed
    }

    /// Merges the junctions joined by an edge shorter than [`JUNCTION_MERGE_FACTOR`] × their
    /// mean width, shortest edge first.
    fn merge_junctions(&mut self) -> bool {
        let within = |edge: &Edge, nodes: &[Node]| {
            let [a, b] = edge.ends;
            edge.length < JUNCTION_MERGE_FACTOR * (nodes[a].radius + nodes[b].radius)
        };
        let mut incident: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        let mut degree = vec![0usize; self.nodes.len()];
        for (e, edge) in self.edges.iter().enumerate().filter(|(_, e)| e.alive) {
            for &n in &edge.ends {
                degree[n] += 1;
            }
            incident[edge.ends[0]].push(e);
            if edge.ends[1] != edge.ends[0] {
                incident[edge.ends[1]].push(e);
            }
        }
        let mut candidates: Vec<usize> = (0..self.edges.len())
            .filter(|&e| {
                let edge = &self.edges[e];
                let [a, b] = edge.ends;
                edge.alive && a != b && degree[a] >= 3 && degree[b] >= 3
            })
            .filter(|&e| within(&self.edges[e], &self.nodes))
            .collect();
        candidates.sort_by(|&x, &y| {
            let (lx, ly) = (self.edges[x].length, self.edges[y].length);
            lx.total_cmp(&ly).then(x.cmp(&y))
        });
        let mut changed = false;
        for e in candidates {
            let [a, b] = self.edges[e].ends;
            // Earlier merges may have made it a loop; radii only grow.
            if !self.edges[e].alive || a == b || !within(&self.edges[e], &self.nodes) {
                continue;
            }
            changed = true;
            self.edges[e].alive = false;
            let (na, nb) = (self.nodes[a].clone(), self.nodes[b].clone());
            let centre = na.centre.midpoint(nb.centre);
            self.nodes[a] = Node {
                centre,
                radius: na.radius.max(nb.radius),
                reach: ((na.centre - centre).hypot() + na.reach)
                    .max((nb.centre - centre).hypot() + nb.reach),
                alive: true,
            };
            self.nodes[b].alive = false;
            for f in std::mem::take(&mut incident[b]) {
                for end in &mut self.edges[f].ends {
                    if *end == b {
                        *end = a;
                    }
                }
                if !incident[a].contains(&f) {
                    incident[a].push(f);
                }
            }
            degree[a] = degree[a] + degree[b] - 2;
        }
        changed
    }

    /// Removes the nodes with exactly two edge ends: two edges become one, a loop through the
    /// node becomes a cycle. (No other node's degree changes, so one pass does.)
    fn dissolve(&mut self, field: &Field<'_>) {
        let mut ends = self.incidence();
        for n in 0..self.nodes.len() {
            if !self.nodes[n].alive || ends[n].len() != 2 {
                continue;
            }
            let [(e1, s1), (e2, s2)] = [ends[n][0], ends[n][1]];
            self.nodes[n].alive = false;
            ends[n].clear();
            self.edges[e1].alive = false;
            if e1 == e2 {
                let mut pixels = std::mem::take(&mut self.edges[e1].pixels);
                if pixels.len() > 1 && pixels.first() == pixels.last() {
                    pixels.pop();
                }
                if pixels.len() >= 3 {
                    self.cycles.push(pixels);
                }
                continue;
            }
            self.edges[e2].alive = false;
            // The first edge towards the node, the second away from it.
            let mut first = std::mem::take(&mut self.edges[e1].pixels);
            if s1 == 0 {
                first.reverse();
            }
            let mut second = std::mem::take(&mut self.edges[e2].pixels);
            if s2 == 1 {
                second.reverse();
            }
            let other1 = self.edges[e1].ends[1 - s1];
            let other2 = self.edges[e2].ends[1 - s2];
            if let (Some(&last), Some(&next)) = (first.last(), second.first()) {
                first.extend(line_between(last, next, field.width));
            }
            let start = usize::from(first.last() == second.first());
            first.extend_from_slice(&second[start..]);
            let length = chain_length(&first, field);
            let e3 = self.edges.len();
            self.edges.push(Edge {
                ends: [other1, other2],
                pixels: first,
                length,
                alive: true,
            });
            // The other ends now belong to the new edge.
            for (other, old, side) in [(other1, (e1, 1 - s1), 0), (other2, (e2, 1 - s2), 1)] {
                if let Some(end) = ends[other].iter_mut().find(|end| **end == old) {
                    *end = (e3, side);
                }
            }
        }
    }
}

/// The pixels strictly between pixels `a` and `b` on a digital straight line (none when they
/// touch): the bridge across a merged junction.
fn line_between(a: u32, b: u32, w: usize) -> Vec<u32> {
    let (w64, a, b) = (w as i64, i64::from(a), i64::from(b));
    let (ax, ay, bx, by) = (a % w64, a / w64, b % w64, b / w64);
    let steps = (bx - ax).abs().max((by - ay).abs());
    (1..steps)
        .map(|k| {
            let t = k as f64 / steps as f64;
            let x = ax + ((bx - ax) as f64 * t).round() as i64;
            let y = ay + ((by - ay) as f64 * t).round() as i64;
            (y * w64 + x) as u32
        })
        .collect()
}
