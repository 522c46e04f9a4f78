//! D* Lite (Koenig & Likhachev, 2002): the shortest path from a moving
//! start to a fixed goal, kept up to date as cell costs change, by
//! repairing only the part of the search the changes reach.
//!
//! The search runs backwards, from the goal: `g[k]` is the price from cell
//! `k` to the goal, `rhs[k]` the one-step look-ahead of it; a cell is
//! consistent when both agree, and only inconsistent cells are queued.
//! Moves and prices are the A* planner's ([`step_cost`]), so both find
//! paths of the same price (tested); the priority queue is a binary heap
//! with lazy deletion (an entry whose key is no longer the cell's is
//! skipped).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::planner::{CostMap, STEPS, octile, step_cost, weight_milli};

/// A price no path has.
const INF: u32 = u32::MAX;
/// The key of a cell that is not queued.
const NOT_QUEUED: [u32; 2] = [INF, INF];

/// An incremental search over one cost map to one goal.
#[derive(Clone, Debug)]
pub struct DStarLite {
    width: usize,
    weight: u64,
    goal: usize,
    start: usize,
    /// The start when the keys were last rebased (the paper's s_last).
    last_start: usize,
    /// Added to every key as the start moves, so old keys stay valid lower bounds.
    km: u32,
    g: Vec<u32>,
    rhs: Vec<u32>,
    queued: Vec<[u32; 2]>,
    heap: BinaryHeap<Reverse<([u32; 2], u32)>>,
    /// Cells expanded so far (for benchmarks).
    pub expanded: u64,
}

fn add(a: u32, b: u64) -> u32 {
    if a == INF { INF } else { (a as u64 + b).min(INF as u64 - 1) as u32 }
}

impl DStarLite {
    /// A search on `costs` from `start` to `goal` (cell indices), with the
    /// planner's `cost_weight`; nothing is searched until [`DStarLite::path`].
    pub fn new(costs: &CostMap, start: usize, goal: usize, cost_weight: f64) -> DStarLite {
        let n = costs.width * costs.height;
        let mut search = DStarLite {
            width: costs.width,
            weight: weight_milli(cost_weight),
            goal,
            start,
            last_start: start,
            km: 0,
            g: vec![INF; n],
            rhs: vec![INF; n],
            queued: vec![NOT_QUEUED; n],
            heap: BinaryHeap::new(),
            expanded: 0,
        };
        search.rhs[goal] = 0;
        search.queue(goal);
        search
    }

    /// The goal cell.
    pub fn goal(&self) -> usize {
        self.goal
    }

    fn h(&self, a: usize, b: usize) -> u32 {
        octile(self.width, a, b).min(INF as u64 - 1) as u32
    }

    fn key(&self, k: usize) -> [u32; 2] {
        let best = self.g[k].min(self.rhs[k]);
        [add(add(best, self.h(self.start, k) as u64), self.km as u64), best]
    }

    fn queue(&mut self, k: usize) {
        let key = self.key(k);
        self.queued[k] = key;
        self.heap.push(Reverse((key, k as u32)));
    }

    /// The smallest valid key queued (stale entries dropped on the way).
    fn top_key(&mut self) -> [u32; 2] {
        while let Some(&Reverse((key, k))) = self.heap.peek() {
            if self.queued[k as usize] == key {
                return key;
            }
            self.heap.pop();
        }
        NOT_QUEUED
    }

    /// Recomputes `rhs[k]` from its successors and queues `k` when inconsistent.
    fn update(&mut self, costs: &CostMap, k: usize) {
        if k != self.goal {
            let (g, weight) = (&self.g, self.weight);
            self.rhs[k] =
                STEPS.into_iter().filter_map(|d| step_cost(costs, k, d, weight)).map(|(n, price)| add(g[n], price)).min().unwrap_or(INF);
        }
        self.queued[k] = NOT_QUEUED;
        if self.g[k] != self.rhs[k] {
            self.queue(k);
        }
    }

    /// Every cell next to `k` (the cells whose moves into `k`, or past it
    /// diagonally, a change at `k` can alter).
    fn around(&self, costs: &CostMap, k: usize) -> impl Iterator<Item = usize> + use<> {
        let (w, h) = (costs.width as i64, costs.height as i64);
        let (i, j) = ((k as i64) % w, (k as i64) / w);
        STEPS.into_iter().filter_map(move |(di, dj)| {
            let (ni, nj) = (i + di, j + dj);
            (ni >= 0 && nj >= 0 && ni < w && nj < h).then_some((nj * w + ni) as usize)
        })
    }

    /// Moves the start to `start` (the robot moved).
    pub fn move_start(&mut self, start: usize) {
        if start != self.start {
            self.start = start;
            self.km = add(self.km, self.h(self.last_start, start) as u64);
            self.last_start = start;
        }
    }

    /// Tells the search that the costs of `cells` changed in `costs`.
    pub fn costs_changed(&mut self, costs: &CostMap, cells: &[usize]) {
        for &c in cells {
            for k in self.around(costs, c) {
                self.update(costs, k);
            }
        }
    }

    /// Expands queued cells until the start's price is settled.
    fn settle(&mut self, costs: &CostMap) {
        loop {
            let top = self.top_key();
            let start_key = self.key(self.start);
            if top >= start_key && self.rhs[self.start] == self.g[self.start] {
                return;
            }
            let Some(Reverse((old_key, k))) = self.heap.pop() else { return };
            let k = k as usize;
            self.queued[k] = NOT_QUEUED;
            self.expanded += 1;
            let new_key = self.key(k);
            if old_key < new_key {
                self.queue(k);
            } else if self.g[k] > self.rhs[k] {
                self.g[k] = self.rhs[k];
                let (gk, weight) = (self.g[k], self.weight);
                for p in self.around(costs, k) {
                    // p's move into k: only p's price through k can improve.
                    let d = ((k % self.width) as i64 - (p % self.width) as i64, (k / self.width) as i64 - (p / self.width) as i64);
                    if p != self.goal
                        && let Some((_, price)) = step_cost(costs, p, d, weight)
                        && add(gk, price) < self.rhs[p]
                    {
                        self.rhs[p] = add(gk, price);
                        self.queued[p] = NOT_QUEUED;
                        if self.g[p] != self.rhs[p] {
                            self.queue(p);
                        }
                    }
                }
            } else {
                self.g[k] = INF;
                self.update(costs, k);
                for p in self.around(costs, k) {
                    self.update(costs, p);
                }
            }
        }
    }

    /// The cheapest path from the start to the goal on `costs` (which must
    /// be the map the search was told about), start and goal included, and
    /// its price; None when there is none.
    pub fn path(&mut self, costs: &CostMap) -> Option<(Vec<usize>, u64)> {
        self.settle(costs);
        if self.g[self.start] == INF {
            return None;
        }
        let mut path = vec![self.start];
        let mut price = 0u64;
        let mut at = self.start;
        while at != self.goal {
            let (next, step) = STEPS
                .into_iter()
                .filter_map(|d| step_cost(costs, at, d, self.weight))
                .filter(|&(n, _)| self.g[n] != INF)
                .min_by_key(|&(n, step)| (self.g[n] as u64 + step, n))?;
            // Descending prices only: a path that would climb is not settled.
            if self.g[next] >= self.g[at] || path.len() > self.g.len() {
                return None;
            }
            price += step;
            path.push(next);
            at = next;
        }
        Some((path, price))
    }
}
