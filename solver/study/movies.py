"""Movies of one run: the 3-D surface coloured by z, the midspan and midchord sections and the
z_center trace with a moving marker, as the paper's supplementary movies show them.

Frames are the run's stored output times, evenly thinned to at most ``max_frames``; the title of
the surface gives t and Delta z = z_max - z_min, as in the paper's snapshots. The file is written with
ffmpeg (H.264 MP4, from the ``imageio-ffmpeg`` package) or, for a ``.gif`` name or where ffmpeg is
not available, as a GIF with pillow. Units: lengths in half-chords L, time in L/U.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.animation as manimation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .outcomes import open_run  # noqa: E402

__all__ = ["render_movie", "frame_indices", "ffmpeg_exe"]

#: colour map of z on the surface (red up, blue down, as the paper's highlighted snapshots)
CMAP = "coolwarm"


def ffmpeg_exe() -> str | None:
    """Path of the ffmpeg binary shipped by imageio-ffmpeg, or None."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:  # noqa: BLE001 - package or binary missing: GIF fallback
        return None


def frame_indices(n_times: int, max_frames: int, t=None, t_range=None) -> np.ndarray:
    """Indices of the stored times shown as frames: those within ``t_range`` (default all),
    evenly thinned to at most ``max_frames`` (first and last kept)."""
    idx = np.arange(n_times)
    if t_range is not None and t is not None:
        t = np.asarray(t)
        idx = idx[(t >= t_range[0]) & (t <= t_range[1])]
    if idx.size <= max_frames:
        return idx
    pick = np.unique(np.round(np.linspace(0, idx.size - 1, max_frames)).astype(int))
    return idx[pick]


def render_movie(
    store, out, *, fps: int = 20, max_frames: int = 300, t_range=None, dpi: int = 80, title: str | None = None
) -> dict:
    """Write the movie of the run ``store`` to ``out`` (.mp4, or .gif). Returns
    ``{"path", "frames", "writer"}`` (the path actually written: ``.gif`` when ffmpeg is missing)."""
    ds = open_run(store)
    t = ds["t"].values
    if t.size == 0:
        raise ValueError(f"{store}: the run has no stored times (status {ds.attrs.get('status')})")
    idx = frame_indices(t.size, max_frames, t, t_range)
    z = ds["r"].sel(xyz="z").values[idx]  # (frames, i, j)
    x = ds["r"].sel(xyz="x").values[idx]
    y = ds["r"].sel(xyz="y").values[idx]
    a1, a2 = ds["alpha1"].values, ds["alpha2"].values
    zc = ds["z_center"].values
    ts = t[idx]
    mi, mj = a1.size // 2, a2.size // 2
    zlim = max(float(np.nanmax(np.abs(z))), 1e-12)

    fig = plt.figure(figsize=(10, 6))
    gs = fig.add_gridspec(3, 2, width_ratios=[1.4, 1], height_ratios=[1, 1, 1], hspace=0.55, wspace=0.25)
    ax3 = fig.add_subplot(gs[:2, 0], projection="3d")
    ax_span = fig.add_subplot(gs[0, 1])
    ax_chord = fig.add_subplot(gs[1, 1])
    ax_zc = fig.add_subplot(gs[2, :])
    fig.suptitle(title or f"run {ds.attrs.get('run_id', '')}", fontsize=10)
    ax_span.set(
        xlim=(a1[0], a1[-1]),
        ylim=(-1.05 * zlim, 1.05 * zlim),
        xlabel=r"$\alpha_1$ ($L$)",
        ylabel=r"$z$ ($L$)",
    )
    ax_chord.set(
        xlim=(a2[0], a2[-1]),
        ylim=(-1.05 * zlim, 1.05 * zlim),
        xlabel=r"$\alpha_2$ ($L$)",
        ylabel=r"$z$ ($L$)",
    )
    for ax, name in ((ax_span, "midspan"), (ax_chord, "midchord")):
        ax.text(0.01, 0.95, name, transform=ax.transAxes, ha="left", va="top", fontsize=9)
        ax.axhline(0.0, color="0.8", lw=0.8)
    d = 0.06 * (a2[-1] - a2[0])  # z = 0 beside the side edges, as the paper's midchord snapshots
    ax_chord.set_xlim(a2[0] - 1.5 * d, a2[-1] + 1.5 * d)
    ax_chord.plot([a2[0] - d, a2[0]], [0, 0], color="orange", lw=1.5)
    ax_chord.plot([a2[-1], a2[-1] + d], [0, 0], color="orange", lw=1.5)
    (l_span,) = ax_span.plot(a1, z[0, :, mj], color="red", lw=1.5)
    (l_chord,) = ax_chord.plot(a2, z[0, mi, :], color="blue", lw=1.5)
    ax_zc.plot(t, zc, color="black", lw=0.8)
    ax_zc.set(xlim=(t[0], t[-1]), xlabel=r"$t$ ($L/U$)", ylabel=r"$z_\mathrm{center}$ ($L$)")
    (marker,) = ax_zc.plot([ts[0]], [zc[idx[0]]], "o", color="red", ms=5)
    norm = matplotlib.colors.Normalize(-zlim, zlim)
    state = {"surf": None}

    def draw(k: int):
        if state["surf"] is not None:
            state["surf"].remove()
        state["surf"] = ax3.plot_surface(
            x[k],
            y[k],
            z[k],
            facecolors=plt.get_cmap(CMAP)(norm(z[k])),
            rstride=1,
            cstride=1,
            linewidth=0,
            antialiased=False,
            shade=False,
        )
        ax3.set_title(rf"$t$ = {ts[k]:.2f}, $\Delta z$ = {np.ptp(z[k]):.3g}", fontsize=10)
        l_span.set_ydata(z[k, :, mj])
        l_chord.set_ydata(z[k, mi, :])
        marker.set_data([ts[k]], [zc[idx[k]]])

    ax3.set(xlim=(-1, 1), ylim=(a2[0], a2[-1]), zlim=(-zlim, zlim), xlabel="$x$", ylabel="$y$", zlabel="$z$")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=CMAP)
    fig.colorbar(sm, ax=ax3, shrink=0.55, pad=0.16).set_label("$z$ ($L$)")
    ax3.view_init(elev=25, azim=-60)
    out = Path(out)
    exe = ffmpeg_exe()
    if out.suffix.lower() == ".gif" or exe is None:
        out = out.with_suffix(".gif")
        writer, name = manimation.PillowWriter(fps=fps), "pillow"
    else:
        matplotlib.rcParams["animation.ffmpeg_path"] = exe
        writer = manimation.FFMpegWriter(
            fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p", "-preset", "veryfast"]
        )
        name = "ffmpeg"
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.with_name(out.stem + ".partial" + out.suffix)
    with writer.saving(fig, str(partial), dpi):
        for k in range(len(idx)):
            draw(k)
            writer.grab_frame()
    plt.close(fig)
    partial.replace(out)
    return {"path": str(out), "frames": int(len(idx)), "writer": name}
