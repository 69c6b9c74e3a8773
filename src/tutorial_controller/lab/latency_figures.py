"""How the benches sum up a list of times, pure (both middlewares' benches use it)."""


def percentile(values, q):
    """Nearest-rank percentile of a non-empty list."""
    ordered = sorted(values)
    rank = max(1, int(round(q / 100.0 * len(ordered) + 0.4999)))
    return ordered[min(rank, len(ordered)) - 1]


def summary_ms(seconds):
    return {'n': len(seconds), 'median_ms': round(1000 * percentile(seconds, 50), 3),
            'p1_ms': round(1000 * percentile(seconds, 1), 3), 'p90_ms': round(1000 * percentile(seconds, 90), 3),
            'p99_ms': round(1000 * percentile(seconds, 99), 3),
            'max_ms': round(1000 * max(seconds), 3), 'mean_ms': round(1000 * sum(seconds) / len(seconds), 3)}
