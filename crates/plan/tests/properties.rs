//! Property tests (proptest): for random grids, A* either returns a valid
//! path no longer than the shortest one or proves there is none.

use std::collections::BinaryHeap;

use proptest::prelude::*;
use slither_plan::planner::{CostMap, astar_cells};

/// Shortest 8-connected, no-corner-cutting path length (1000 per straight
/// step, 1414 per diagonal), by Dijkstra.
fn shortest(free: &[bool], w: usize, h: usize, start: usize, goal: usize) -> Option<u64> {
    let ok = |i: i64, j: i64| i >= 0 && j >= 0 && (i as usize) < w && (j as usize) < h && free[j as usize * w + i as usize];
    let mut best = vec![u64::MAX; free.len()];
    let mut heap = BinaryHeap::new();
    best[start] = 0;
    heap.push(std::cmp::Reverse((0u64, start)));
    while let Some(std::cmp::Reverse((d, k))) = heap.pop() {
        if k == goal {
            return Some(d);
        }
        if d > best[k] {
            continue;
        }
        let (i, j) = ((k % w) as i64, (k / w) as i64);
        for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (ni, nj) = (i + di, j + dj);
            if !ok(ni, nj) || (di != 0 && dj != 0 && !(ok(ni, j) && ok(i, nj))) {
                continue;
            }
            let nd = d + if di != 0 && dj != 0 { 1414 } else { 1000 };
            let n = nj as usize * w + ni as usize;
            if nd < best[n] {
                best[n] = nd;
                heap.push(std::cmp::Reverse((nd, n)));
            }
        }
    }
    None
}

fn grid() -> impl Strategy<Value = (usize, usize, Vec<bool>, usize, usize)> {
    (2usize..24, 2usize..24)
        .prop_flat_map(|(w, h)| (Just(w), Just(h), proptest::collection::vec(proptest::bool::weighted(0.7), w * h), 0..w * h, 0..w * h))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn astar_finds_a_valid_shortest_path_or_proves_none((w, h, mut free, start, goal) in grid()) {
        free[start] = true;
        free[goal] = true;
        let costs = CostMap { width: w, height: h, cost: free.iter().map(|&f| if f { 0 } else { 255 }).collect() };
        let reference = shortest(&free, w, h, start, goal);
        match astar_cells(&costs, start, goal, 0.0) {
            None => prop_assert_eq!(reference, None, "A* found nothing but a path exists"),
            Some((cells, cost)) => {
                prop_assert_eq!(cells[0], start);
                prop_assert_eq!(*cells.last().unwrap(), goal);
                let mut length = 0u64;
                for pair in cells.windows(2) {
                    let (a, b) = (pair[0], pair[1]);
                    prop_assert!(free[b], "path enters an obstacle at {}", b);
                    let (ai, aj, bi, bj) = ((a % w) as i64, (a / w) as i64, (b % w) as i64, (b / w) as i64);
                    let (di, dj) = (bi - ai, bj - aj);
                    prop_assert!(di.abs() <= 1 && dj.abs() <= 1 && (di, dj) != (0, 0), "not 8-connected");
                    if di != 0 && dj != 0 {
                        prop_assert!(free[aj as usize * w + bi as usize] && free[bj as usize * w + ai as usize], "cuts a corner");
                        length += 1414;
                    } else {
                        length += 1000;
                    }
                }
                prop_assert_eq!(length, cost);
                prop_assert!(reference.is_some_and(|r| cost <= r), "A* {} vs shortest {:?}", cost, reference);
            }
        }
    }
}
