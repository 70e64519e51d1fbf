"""PNG plots of a session: belief over time with the true goal shaded; error, filtered
error, decision and LOA over time."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from teleop_common.contract import LOA  # noqa: E402

_COLOURS = plt.get_cmap('tab10').colors


def goal_colours(n):
    """n colours that all differ: tab10 up to 10 goals, tab20 up to 20, then n evenly
    spaced hues (a cycled palette would give two goals one colour)."""
    if n <= 10:
        return list(_COLOURS[:n])
    if n <= 20:
        return list(plt.get_cmap('tab20').colors[:n])
    return [plt.get_cmap('hsv')(k / n) for k in range(n)]


def belief_plot(path, run, segs, title, clicks=()):
    """Belief per goal over time, the goal named in a band above (with its name where
    there is room); background shaded by the operator's true goal, named at the bottom."""
    many = len(run.names) > 6
    fig, ax = plt.subplots(figsize=(12 if many else 10, 4), dpi=110)
    colours = goal_colours(len(run.names))
    span = (run.times[-1] - run.times[0]) if len(run.times) > 1 else 0.0
    for seg in segs:
        ax.axvspan(seg.start, seg.end, color=colours[seg.goal], alpha=0.12, lw=0)
        if span and seg.end - seg.start > 0.04 * span:
            ax.text(seg.start + 0.005 * span, 0.02, f'true: {run.names[seg.goal]}',
                    fontsize=7, va='bottom')
    for i, name in enumerate(run.names):
        ax.plot(run.times, run.beliefs[:, i], color=colours[i], lw=1.6, label=f'P({name})')
    # The goal named at each update (the tie rule may keep one that is not the most
    # probable): a band above the curves, in that goal's colour.
    if len(run.times):
        ends = np.append(run.times[1:], run.times[-1] + np.median(np.diff(run.times))
                         if len(run.times) > 1 else run.times[-1])
        change = np.flatnonzero(np.diff(run.estimates)) + 1
        for a, b in zip(np.append(0, change), np.append(change, len(run.times))):
            if run.estimates[a] >= 0:
                width = ends[b - 1] - run.times[a]
                ax.broken_barh([(run.times[a], width)], (1.03, 0.05),
                               color=colours[run.estimates[a]])
                if span and width > 0.04 * span:
                    ax.text(run.times[a] + width / 2, 1.055, run.names[run.estimates[a]],
                            fontsize=6, ha='center', va='center')
    for t in clicks:
        ax.axvline(t, color='k', ls=':', lw=1)
    ax.set_ylim(0, 1.1)
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_xlabel('simulated time (s)')
    ax.set_ylabel('belief')
    ax.set_title(title + ' - shading: true goal, top band: goal named'
                 + (', dotted: clicks' if clicks else ''))
    if many:
        ax.legend(loc='upper left', bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  ncol=-(-len(run.names) // 14))
    else:
        ax.legend(loc='upper left', bbox_to_anchor=(0.0, 0.93), ncol=len(run.names),
                  fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def mi_plot(path, session, title, onsets=()):
    """Raw error, EMA, fuzzy decision and LOA over time, degradation onsets marked."""
    fig, axes = plt.subplots(4, 1, figsize=(10, 7), dpi=110, sharex=True)
    series = [('error', 'raw error (m/s)'), ('error_ema', 'filtered error (m/s)'),
              ('decision', 'decision (> 0: switch)')]
    for ax, (key, label) in zip(axes, series):
        data = session.mi.get(key)
        if data is not None and len(data):
            ax.plot(data[:, 0], data[:, 1], '.', ms=2.5, color='tab:blue')
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[1].axhline(0.07, color='tab:red', ls='--', lw=0.8, label='threshold 0.07')
    axes[1].legend(fontsize=7, loc='upper left')
    axes[2].axhline(0.0, color='k', lw=0.6)
    if session.loa:
        t = [a for a, _ in session.loa] + [session.end]
        levels = [b for _, b in session.loa]
        axes[3].step(t, levels + levels[-1:], where='post', color='tab:green')
    axes[3].set_yticks([int(v) for v in LOA])
    axes[3].set_yticklabels([v.name.lower() for v in LOA], fontsize=8)
    axes[3].set_ylabel('LOA', fontsize=8)
    axes[3].grid(alpha=0.3)
    axes[3].set_xlabel('simulated time (s)')
    for kind, t in onsets:
        for ax in axes:
            ax.axvline(t, color='tab:orange', ls=':', lw=1)
    axes[0].set_title(title + (' - dotted: degradation onsets' if onsets else ''))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def bars(path, rows, title, ylabel):
    """Grouped bars with SD error bars: rows = [(group, {series: (mean, sd)})]; a group
    without a series (a partial run) has no bar for it."""
    fig, ax = plt.subplots(figsize=(10, 4), dpi=110)
    series = list(dict.fromkeys(name for _, cells in rows for name in cells))
    width = 0.8 / max(len(series), 1)
    for k, name in enumerate(series):
        means = [r[1].get(name, (np.nan, np.nan))[0] for r in rows]
        sds = [r[1].get(name, (np.nan, np.nan))[1] for r in rows]
        x = np.arange(len(rows)) + (k - (len(series) - 1) / 2) * width
        ax.bar(x, means, width, yerr=sds, capsize=2, label=name, color=_COLOURS[k % 10])
    ax.set_xticks(np.arange(len(rows)))
    ax.set_xticklabels([r[0] for r in rows])
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(axis='y', alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
