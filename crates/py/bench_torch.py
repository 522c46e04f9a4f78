"""Learner updates per second: slither's (`slither bench learn`) against the
same update written in PyTorch, batch 256, one thread each, in alternating
rounds (the median of each is reported, and their ratio).

The networks and the update are those of `slither bench learn`:
- `default`: TD3, actor and twin critics 128-128, target-action noise 0.2
  clipped at 0.5, the actor and the targets updated every second update;
- `paper`: DDPG, actor 512-256-128, critic 512-512-256, everything every
  update.
Observations have 21 values and actions 7; Adam; Polyak averaging.

    pip install torch
    python crates/py/bench_torch.py --slither target/release/slither [--rounds 3] [--seconds 5]
"""

import argparse
import json
import statistics
import subprocess
import time

import torch
from torch import nn

OBS, ACT, BATCH = 21, 7, 256


def mlp(sizes, out_tanh):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes):
            layers.append(nn.ReLU())
    if out_tanh:
        layers.append(nn.Tanh())
    return nn.Sequential(*layers)


class Learner:
    def __init__(self, actor_hidden, critic_hidden, twin, delay, lr=1e-3):
        self.actor = mlp([OBS, *actor_hidden, ACT], True)
        self.critics = [mlp([OBS + ACT, *critic_hidden, 1], False) for _ in range(2 if twin else 1)]
        self.actor_t = mlp([OBS, *actor_hidden, ACT], True)
        self.critics_t = [mlp([OBS + ACT, *critic_hidden, 1], False) for _ in self.critics]
        self.actor_t.load_state_dict(self.actor.state_dict())
        for c, t in zip(self.critics, self.critics_t):
            t.load_state_dict(c.state_dict())
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=lr)
        self.critic_opt = torch.optim.Adam([p for c in self.critics for p in c.parameters()], lr=lr)
        self.twin, self.delay, self.updates = twin, delay, 0
        g = torch.Generator().manual_seed(0)
        n = 10_000
        self.obs = torch.randn(n, OBS, generator=g)
        self.act = torch.rand(n, ACT, generator=g) * 2 - 1
        self.rew = torch.randn(n, 1, generator=g)
        self.next_obs = torch.randn(n, OBS, generator=g)

    def update(self):
        idx = torch.randint(0, self.obs.shape[0], (BATCH,))
        obs, act, rew, next_obs = self.obs[idx], self.act[idx], self.rew[idx], self.next_obs[idx]
        with torch.no_grad():
            next_act = self.actor_t(next_obs)
            if self.twin:
                noise = (torch.randn_like(next_act) * 0.2).clamp(-0.5, 0.5)
                next_act = (next_act + noise).clamp(-1, 1)
            target_in = torch.cat([next_obs, next_act], 1)
            q_next = torch.min(torch.stack([t(target_in) for t in self.critics_t]), 0).values
            y = rew + 0.95 * q_next
        current_in = torch.cat([obs, act], 1)
        loss = sum(((c(current_in) - y) ** 2).mean() for c in self.critics)
        self.critic_opt.zero_grad()
        loss.backward()
        self.critic_opt.step()
        self.updates += 1
        if self.updates % self.delay == 0:
            actor_loss = -self.critics[0](torch.cat([obs, self.actor(obs)], 1)).mean()
            self.actor_opt.zero_grad()
            actor_loss.backward()
            self.actor_opt.step()
            with torch.no_grad():
                pairs = [(self.actor, self.actor_t)] + list(zip(self.critics, self.critics_t))
                for net, target in pairs:
                    for p, pt in zip(net.parameters(), target.parameters()):
                        pt.mul_(1 - 0.005).add_(p, alpha=0.005)


def torch_rate(kind, seconds):
    if kind == "default":
        learner = Learner([128, 128], [128, 128], twin=True, delay=2)
    else:
        learner = Learner([512, 256, 128], [512, 512, 256], twin=False, delay=1)
    for _ in range(5):
        learner.update()
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        learner.update()
        n += 1
    return n / (time.perf_counter() - start)


def slither_rates(binary):
    out = subprocess.run([binary, "bench", "learn", "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])["updates_per_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slither", required=True, help="the slither binary")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=5.0, help="per PyTorch measurement")
    ap.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    args = ap.parse_args()
    torch.set_num_threads(1)
    rates = {k: {"slither": [], "torch": []} for k in ("default", "paper")}
    for r in range(args.rounds):
        ours = slither_rates(args.slither)
        for kind in rates:
            rates[kind]["slither"].append(ours[kind])
            rates[kind]["torch"].append(torch_rate(kind, args.seconds))
        print(f"round {r + 1}/{args.rounds}: " + ", ".join(f"{k} {v['slither'][-1]:.0f} vs {v['torch'][-1]:.0f}" for k, v in rates.items()))
    summary = {}
    for kind, v in rates.items():
        ours, theirs = statistics.median(v["slither"]), statistics.median(v["torch"])
        summary[kind] = {"slither_updates_per_s": ours, "torch_updates_per_s": theirs, "ratio": ours / theirs}
        print(f"{kind}: slither {ours:.1f}, PyTorch {theirs:.1f} updates/s: {ours / theirs:.2f}×")
    print(f"torch {torch.__version__}, {torch.get_num_threads()} thread")
    if args.json:
        print(json.dumps(summary))


if __name__ == "__main__":
    main()
