#!/usr/bin/env python3
"""Compare luminance-camera images (lightguide eye.csv or bench/cycles CSVs); standard library only.

  compare.py exact  --ior 1.49 --incidence-deg 30 --le 100  RUN...
      every pixel against the exact value Le * (1 - R) / (1 + R), R the unpolarised Fresnel
      reflectance (the rod seen end on through a lossless dielectric, all orders of the two
      end-face reflections summed). Or give the value itself: --value V.
  compare.py blocks --ref REF.csv [--ref REF2.csv ...] [--block 8]  RUN...
      means of BLOCK x BLOCK pixel blocks against the reference's blocks. Several --ref files
      (independent renders, e.g. different seeds) are averaged and their spread estimates the
      reference's own noise; a single reference with a stderr_cd_m2 column (a lightguide run)
      uses that. The estimate is subtracted from each MSE ("MSE-ref").

RUN is NAME=IMAGE.csv[,TIMING.json]; TIMING.json gives "render_seconds" (render_rod.py) or
"seconds" (lightguide timing.json). The first RUN is the baseline of the MSE ratio column
(ratio = MSE(run) / MSE(first run); > 1 means the run is worse at its time).
Also: compare.py fresnel --ior N --incidence-deg A   prints R and (1-R)/(1+R).
"""
import argparse
import json
import math
import sys


def fresnel_unpolarised(n, theta_deg):
    ci = math.cos(math.radians(theta_deg))
    si = math.sin(math.radians(theta_deg))
    st = si / n
    if st >= 1:
        return 1.0
    ct = math.sqrt(1 - st * st)
    rs = (ci - n * ct) / (ci + n * ct)
    rp = (n * ci - ct) / (n * ci + ct)
    return 0.5 * (rs * rs + rp * rp)


def read_image(path):
    """Return (dict (px, py) -> value, dict (px, py) -> stderr or None, width, height)."""
    vals, errs = {}, {}
    header = None
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            cells = [c.strip() for c in line.split(",")]
            if header is None:
                header = cells
                for k in ("px", "py", "luminance_cd_m2"):
                    if k not in header:
                        sys.exit(f"compare.py: {path}: header lacks '{k}' ({header})")
                ix, iy, iv = header.index("px"), header.index("py"), header.index("luminance_cd_m2")
                ie = header.index("stderr_cd_m2") if "stderr_cd_m2" in header else None
                continue
            key = (int(cells[ix]), int(cells[iy]))
            vals[key] = float(cells[iv])
            if ie is not None:
                errs[key] = float(cells[ie])
    if not vals:
        sys.exit(f"compare.py: {path}: no pixels")
    w = 1 + max(k[0] for k in vals)
    h = 1 + max(k[1] for k in vals)
    if len(vals) != w * h:
        sys.exit(f"compare.py: {path}: {len(vals)} pixels, not a full {w} x {h} image")
    return vals, (errs if errs else None), w, h


def read_seconds(path):
    if not path:
        return None
    with open(path) as f:
        j = json.load(f)
    for k in ("render_seconds", "seconds"):
        if k in j:
            return float(j[k])
    return None


def parse_run(text):
    if "=" not in text:
        sys.exit(f"compare.py: RUN must be NAME=IMAGE.csv[,TIMING.json], got '{text}'")
    name, rest = text.split("=", 1)
    parts = rest.split(",")
    return name, parts[0], (parts[1] if len(parts) > 1 else None)


def blocks(vals, w, h, b):
    if w % b or h % b:
        sys.exit(f"compare.py: {w} x {h} image does not split into {b} x {b} blocks")
    out = {}
    for by in range(h // b):
        for bx in range(w // b):
            s = 0.0
            for y in range(by * b, by * b + b):
                for x in range(bx * b, bx * b + b):
                    s += vals[(x, y)]
            out[(bx, by)] = s / (b * b)
    return out


def table(rows, cols):
    widths = [max(len(c), *(len(r[i]) for r in rows)) for i, c in enumerate(cols)]
    line = "  ".join(c.rjust(widths[i]) if i else c.ljust(widths[i]) for i, c in enumerate(cols))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(v.rjust(widths[i]) if i else v.ljust(widths[i]) for i, v in enumerate(r)))


def fmt(x, spec=".4g"):
    return "-" if x is None else format(x, spec)


def cmd_exact(a):
    if a.value is not None:
        exact = a.value
    else:
        if None in (a.ior, a.incidence_deg, a.le):
            sys.exit("compare.py exact: give --value, or --ior, --incidence-deg and --le")
        R = fresnel_unpolarised(a.ior, a.incidence_deg)
        exact = a.le * (1 - R) / (1 + R)
        print(f"exact: R = {R:.6f}, (1-R)/(1+R) = {(1 - R) / (1 + R):.6f}, value = {exact:.6f} cd/m^2")
    res = []
    for text in a.runs:
        name, csv, tj = parse_run(text)
        vals, _, w, h = read_image(csv)
        n = len(vals)
        mean = sum(vals.values()) / n
        mse = sum((v - exact) ** 2 for v in vals.values()) / n
        res.append({"name": name, "seconds": read_seconds(tj), "pixels": n, "mean": mean,
                    "bias": mean - exact, "mse": mse, "rmse": math.sqrt(mse), "rel_rmse": math.sqrt(mse) / exact})
    base = res[0]["mse"] if res else None
    rows = []
    for r in res:
        r["mse_ratio"] = r["mse"] / base if base else None
        r["mse_x_time"] = r["mse"] * r["seconds"] if r["seconds"] is not None else None
        rows.append([r["name"], fmt(r["seconds"], ".3f"), fmt(r["mean"], ".5f"), fmt(r["bias"], "+.4f"),
                     fmt(r["rmse"], ".4f"), fmt(r["rel_rmse"], ".3e"), fmt(r["mse_ratio"], ".3f"),
                     fmt(r["mse_x_time"], ".4g")])
    table(rows, ["run", "seconds", "mean", "bias", "RMSE", "rel RMSE", "MSE/MSE[0]", "MSE*s"])
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"exact": exact, "runs": res}, f, indent=2)


def cmd_blocks(a):
    b = a.block
    refs = [read_image(p) for p in a.ref]
    w, h = refs[0][2], refs[0][3]
    ref_blocks_each = [blocks(r[0], w, h, b) for r in refs]
    keys = sorted(ref_blocks_each[0])
    K = len(refs)
    ref = {k: sum(rb[k] for rb in ref_blocks_each) / K for k in keys}
    ref_var = None
    how = "none (one reference without stderr)"
    if K > 1:
        # variance of the mean of K independent renders, per block, averaged over the blocks
        ref_var = sum(sum((rb[k] - ref[k]) ** 2 for rb in ref_blocks_each) / (K - 1) / K for k in keys) / len(keys)
        how = f"spread of {K} independent reference renders"
    elif refs[0][1] is not None:
        errs = refs[0][1]
        tot = 0.0
        for (bx, by) in keys:
            s = sum(errs[(x, y)] ** 2 for y in range(by * b, by * b + b) for x in range(bx * b, bx * b + b))
            tot += s / (b * b) ** 2
        ref_var = tot / len(keys)
        how = "reference's stderr_cd_m2 column"
    ref_mean = sum(ref.values()) / len(keys)
    print(f"reference: {K} image(s), {len(keys)} blocks of {b} x {b}, mean block {ref_mean:.6g} cd/m^2, "
          f"own noise (block variance) {fmt(ref_var, '.4g')} from {how}")
    res = []
    for text in a.runs:
        name, csv, tj = parse_run(text)
        vals, _, w2, h2 = read_image(csv)
        if (w2, h2) != (w, h):
            sys.exit(f"compare.py: {csv}: {w2} x {h2}, reference is {w} x {h}")
        bl = blocks(vals, w, h, b)
        mse_raw = sum((bl[k] - ref[k]) ** 2 for k in keys) / len(keys)
        mse = mse_raw - ref_var if ref_var is not None else mse_raw
        mean = sum(bl.values()) / len(keys)
        res.append({"name": name, "seconds": read_seconds(tj), "mean_block": mean, "mse_raw": mse_raw,
                    "mse": mse, "rmse": math.sqrt(mse) if mse > 0 else 0.0,
                    "rel_rmse": (math.sqrt(mse) / ref_mean) if mse > 0 and ref_mean else None})
    base = res[0]["mse"] if res else None
    base_t = res[0]["seconds"] if res else None
    rows = []
    for r in res:
        r["mse_ratio"] = r["mse"] / base if base and base > 0 else None
        # MSE x time against the first run's: the ratio at equal time when MSE falls like 1/t.
        r["mse_x_time_ratio"] = (r["mse"] * r["seconds"] / (base * base_t)
                                 if base and base > 0 and r["seconds"] and base_t else None)
        rows.append([r["name"], fmt(r["seconds"], ".3f"), fmt(r["mean_block"], ".5g"), fmt(r["mse_raw"], ".4g"),
                     fmt(r["mse"], ".4g"), fmt(r["rmse"], ".4g"), fmt(r["rel_rmse"], ".3e"), fmt(r["mse_ratio"], ".3f"),
                     fmt(r["mse_x_time_ratio"], ".3f")])
    table(rows, ["run", "seconds", "mean block", "MSE raw", "MSE-ref", "RMSE", "rel RMSE", "MSE/MSE[0]",
                 "MSE*s/[0]"])
    if ref_var is not None and res and min(r["mse_raw"] for r in res) < 3 * ref_var:
        print("warning: the reference's own noise is not small against the runs' errors; use a longer reference")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"block": b, "reference": a.ref, "reference_block_variance": ref_var, "runs": res}, f, indent=2)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("exact")
    e.add_argument("--value", type=float)
    e.add_argument("--ior", type=float)
    e.add_argument("--incidence-deg", type=float)
    e.add_argument("--le", type=float)
    e.add_argument("--json")
    e.add_argument("runs", nargs="+")
    bl = sub.add_parser("blocks")
    bl.add_argument("--ref", action="append", required=True)
    bl.add_argument("--block", type=int, default=8)
    bl.add_argument("--json")
    bl.add_argument("runs", nargs="+")
    fr = sub.add_parser("fresnel")
    fr.add_argument("--ior", type=float, required=True)
    fr.add_argument("--incidence-deg", type=float, required=True)
    a = p.parse_args()
    if a.cmd == "exact":
        cmd_exact(a)
    elif a.cmd == "blocks":
        cmd_blocks(a)
    else:
        R = fresnel_unpolarised(a.ior, a.incidence_deg)
        print(f"R = {R:.6f}  (1-R)/(1+R) = {(1 - R) / (1 + R):.6f}")


if __name__ == "__main__":
    main()
