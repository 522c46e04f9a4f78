# A Ray cluster of your own machines for slither.ray and slither.rllib
# (Ray's "local" provider: machines you can ssh into). Start it with
#   ray up examples/ray-cluster.yaml
# then, on the head (`ray attach examples/ray-cluster.yaml`):
#   python -m slither.ray --address auto eval --episodes 400
#   python -m slither.ray --address auto sweep --seeds 1 2 3 4 --set rollout.n_step=1,3 --out sweep
# Edit the addresses and the user; every node needs the same Python, a
# Rust toolchain (or a wheel built with `maturin build --release`), and the
# slither binary on its PATH for sweeps.
cluster_name: slither
provider:
  type: local
  head_ip: 10.0.0.1
  worker_ips: [10.0.0.2, 10.0.0.3]
auth:
  ssh_user: ubuntu
  ssh_private_key: ~/.ssh/id_ed25519
setup_commands:
  - pip install "slither-cobra[ray]"  # or: pip install /shared/slither_cobra-*.whl
  - cargo install --path ~/slither/crates/cli  # the slither binary a sweep trains with
# Recent Ray versions refuse `ray start` without an authentication token:
# put the same token on every node (`ray get-auth-token --generate` on one,
# then RAY_AUTH_TOKEN=... on all).
head_start_ray_commands:
  - ray stop
  - ray start --head --port=6379 --autoscaling-config=~/ray_bootstrap_config.yaml
worker_start_ray_commands:
  - ray stop
  - ray start --address=$RAY_HEAD_IP:6379
