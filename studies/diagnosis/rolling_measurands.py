"""The rolling laws' signatures with and without the measurands that see low relative
spin (docs/diagnosis.md, The rolling laws told apart).

Reads measure JSON files named GROUP_sSEED.json (GROUP: base, const_hi, epsd_hi,
visc_hi) from the folder given, as studies/diagnosis/rolling_measurands.sh writes them.
For each pair of laws: law B's signature scaled to match law A's on the older
measurands (least squares, in base-seed sd), and what is left on the new ones; the
cosine of the two signatures without and with the new measurands.
Run with /usr/bin/python3 (numpy)."""
import glob, json, math, os, sys
import numpy as np

NEW = ["track.carried_fraction", "gyro.off_axis_rms", "gyro.accel_bias_y", "gyro.accel_bias_z"]


def features(m):
    out = {}
    for e in ["E_p", "E_k", "E_r", "p_W_per_kg"]:
        s = m.get(e, {})
        for k in ["mean", "sd", "skewness"]:
            if k in s:
                out[f"{e}.{k}"] = s[k]
        if s.get("kurtosis", 0) > 0:
            out[f"{e}.log_kurtosis"] = math.log(s["kurtosis"])
        q = s.get("quantiles_0_to_1_by_0.01")
        if q and len(q) == 101:
            for p in (10, 50, 90):
                out[f"{e}.q{p}"] = q[p]
    for k, v in m.get("zones", {}).get("fractions", {}).items():
        out["zones." + k] = v
    for k in ["toe_deg", "shoulder_deg", "x_mean_m", "y_mean_m", "r_outer_m"]:
        if k in m.get("track_profile", {}):
            out["track." + k] = m["track_profile"][k]
    out["gyro.clip_fraction"] = m["gyro_clip"]["fraction_any_axis"]
    out["torque.mean_Nm"] = m["drive_torque"]["mean_Nm"]
    for k, v in m["drive_torque"].get("shares", {}).items():
        out["torque.share_" + k] = v
    out["track.carried_fraction"] = m["carried"]["fraction"]
    out["gyro.off_axis_rms"] = m["gyro_off_axis"]["rms_rad_s"]
    b = m["gyro_accel_bias"]["bias_rad_s"]
    out["gyro.accel_bias_y"], out["gyro.accel_bias_z"] = b[1], b[2]
    return out


def main(folder):
    rows = {}
    for f in sorted(glob.glob(os.path.join(folder, "*_s*.json"))):
        group = os.path.basename(f)[:-5].rsplit("_s", 1)[0]
        rows.setdefault(group, []).append(features(json.load(open(f))))
    keys = sorted(rows["base"][0])
    base = np.array([[r[k] for k in keys] for r in rows["base"]])
    mu, sd = base.mean(0), base.std(0, ddof=1)
    sd[sd == 0] = np.inf
    laws = [g for g in ("const_hi", "epsd_hi", "visc_hi") if g in rows]
    sig, se = {}, {}
    for g in laws:
        a = np.array([[r[k] for k in keys] for r in rows[g]])
        sig[g] = (a.mean(0) - mu) / sd
        se[g] = np.sqrt(a.var(0, ddof=1) / len(a) + base.var(0, ddof=1) / len(base)) / sd
    print(f"seeds: " + ", ".join(f"{g} {len(rows[g])}" for g in ["base"] + laws))
    print("%-26s" % "measurand (shift, base sd)" + "".join("%16s" % g for g in laws))
    for i, k in enumerate(keys):
        print("%-26s" % k + "".join("%9.2f +-%4.2f" % (sig[g][i], se[g][i]) for g in laws))
    new = [i for i, k in enumerate(keys) if k in NEW]
    old = [i for i, k in enumerate(keys) if k not in NEW]
    cos = lambda a, b: float(a @ b / np.linalg.norm(a) / np.linalg.norm(b))
    print("\npair                 cos(old)  cos(all)  left on the new ones after matching B to A on the old (base sd)")
    for i, a in enumerate(laws):
        for b in laws[i + 1:]:
            x, y = sig[a], sig[b]
            s = (x[old] @ y[old]) / (y[old] @ y[old])
            r = x - s * y
            left = ", ".join(f"{keys[j]} {r[j]:+.2f}" for j in new)
            print(f"{a:9s} {b:9s}  {cos(x[old], y[old]):8.3f}  {cos(x, y):8.3f}  (scale {s:.2f}) {left}")


if __name__ == "__main__":
    main(sys.argv[1])
