# gaugeFigures: the 3D validation report's figures, ours over the MARIN record.
import os

from gaugeInput import HEIGHT_GAUGES
from gaugeMeasures import PEAK_WINDOW, centred_running_mean


def figures(out, name, h, praw, p, record, filtered=None, window=None):
    """filtered: (times, values) of P1 as the run's timeAverage probe wrote it, or None."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    rt = record["t"]
    end = max(h["H2"][0][-1], p["P1"][0][-1])
    xmax = min(rt[-1], max(6.0, end))
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, g in zip(axes, ("H2", "H4")):
        ax.plot(rt, record[g], "k-", lw=0.8, label="MARIN record")
        ax.plot(h[g][0], h[g][1], "-", color="tab:blue", lw=0.9, label="pcisphFoam (hB)")
        ax.set_title("%s, x = %g m" % (g, HEIGHT_GAUGES[g][0]))
        ax.set_xlabel("time from gate release (s)")
        ax.set_ylabel("water height (m)")
        ax.set_xlim(0, xmax)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + "-heights.png"), dpi=100)
    plt.close(fig)

    fig, axes = plt.subplots(3, 2, figsize=(11, 10))
    rm = centred_running_mean(rt, record["P1"], PEAK_WINDOW)
    om = centred_running_mean(p["P1"][0], p["P1"][1], PEAK_WINDOW)
    panels = [("P1 raw" + (" and filtered in the run" if filtered is not None else ""), (rt, record["P1"]), (p["P1"][0], praw["P1"]), (0, xmax)),
              ("P1, 5 ms centred mean", rm, om, (0, xmax)),
              ("P1, 5 ms centred mean: the impact", rm, om, (0.3, 0.8))]
    panels += [("%s raw" % s, (rt, record[s]), (p[s][0], praw[s]), (0, xmax)) for s in ("P2", "P3", "P4")]
    for k, (ax, (title, rec, ours, xlim)) in enumerate(zip(axes.flat, panels)):
        ax.plot(rec[0], rec[1] / 1000, "k-", lw=0.6, label="MARIN record")
        ax.plot(ours[0], ours[1] / 1000, "-", color="tab:red", lw=0.6, alpha=0.85,
                label="pcisphFoam, raw" if k == 0 else "pcisphFoam")
        if filtered is not None and k in (0, 2):  # raw and filtered P1 together
            ax.plot(filtered[0], filtered[1] / 1000, "-", color="tab:blue", lw=0.9,
                    label="pcisphFoam, timeAverage %g s (trailing)" % window)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("time from gate release (s)")
        ax.set_ylabel("pressure (kPa)")
        ax.set_xlim(*xlim)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + "-pressures.png"), dpi=100)
    plt.close(fig)
    return True
