"""Open-loop sidewinding on slopes: up, down and across the direction it travels on flat ground (docs/BENCHMARKS.md, Terrain)."""
import json, math, subprocess, csv
B = "target/release/slither"  # run from the repository root after cargo build --release
def run(terrain, seconds=10):
    out = subprocess.run([B, "gait", "--preset", "sidewind", "--seconds", str(seconds), "--terrain", terrain, "--out", "slither-out/slopes", "--json"], capture_output=True, text=True, check=True).stdout
    j = json.loads(out.strip().splitlines()[-1])
    rows = list(csv.DictReader(open("slither-out/slopes/com.csv")))
    dx = float(rows[-1]["x_m"]) - float(rows[0]["x_m"]); dy = float(rows[-1]["y_m"]) - float(rows[0]["y_m"]); dz = float(rows[-1]["z_m"]) - float(rows[0]["z_m"])
    return j["mean_speed_mps"], math.degrees(math.atan2(dy, dx)), dz
v0, phi, _ = run("flat")
print(f"flat: {v0:.3f} m/s toward {phi:.0f}°")
res = {"flat": [v0, phi]}
for deg in [5, 10, 15]:
    for name, az in [("up", phi), ("down", phi + 180), ("across", phi + 90)]:
        v, d, dz = run(f"slope:{deg}:{az:.1f}")
        res[f"{deg} {name}"] = [v, d, dz]
        print(f"slope {deg}° {name}: {v:.3f} m/s toward {d:.0f}°, climbed {dz:+.2f} m")
json.dump(res, open("docs/eval/terrain/slopes.json", "w"), indent=1)
