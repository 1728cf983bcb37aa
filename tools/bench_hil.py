#!/usr/bin/env python3
"""bench_hil.py - `make bench-hil`: gearc --hil free-running on socketcand
loopback, fed by python-can, at 1 kHz and 10 kHz.

Per run: overruns, wake-up jitter and compute time per tick (gearc's own
statistics) and the round-trip latency command -> echoing status frame as
python-can sees it. Targets (issue 4): 0 overruns at 10 kHz over 30 s on a
2-core machine; round-trip p99 <= 2 ms at 1 kHz. A benchmark: it reports,
it does not fail on a missed target (exit 1 only when a run fails).

  .venv/bin/python tools/bench_hil.py [--gearc build/gearc] [--seconds 30]
      [--rates 1000,10000] [--feed-rate 1000] [--rt] [--spin-us N]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gear_hil  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gearc", default=gear_hil.DEFAULT_GEARC)
    ap.add_argument("--params", default=os.path.join(ROOT, "examples", "table1.params"))
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--rates", default="1000,10000", help="gearc tick rates, Hz")
    ap.add_argument("--feed-rate", type=float, default=1000.0,
                    help="commands per second from python-can (its reading of the "
                    "state frames limits it; 1 kHz keeps up)")
    ap.add_argument("--rt", action="store_true", help="run gearc with --rt")
    ap.add_argument("--spin-us", type=int, default=0,
                    help="gearc --spin-us (capped at 70%% of the period)")
    ap.add_argument("--tin", default="sine 0 5 2", help="T_in profile of the feed")
    args = ap.parse_args(argv)
    rows = []
    for rate in (int(r) for r in args.rates.split(",")):
        period_us = int(round(1e6 / rate))
        extra = ["--period-us", str(period_us), "--duration", repr(args.seconds + 1.0)]
        if args.rt:
            extra.append("--rt")
        if args.spin_us > 0:
            extra += ["--spin-us", str(min(args.spin_us, int(0.7 * period_us)))]
        g, port, h = gear_hil.start_gearc(args.gearc, args.params, "socketcand:127.0.0.1:0",
                                          extra)
        feed = argparse.Namespace(
            interface="socketcand", channel="vcan0", host="127.0.0.1", port=port,
            rate=min(args.feed_rate, rate), period_us=period_us, duration=args.seconds,
            ticks=None, lockstep=False, window=1, timeout=5.0,
            base_id=gear_hil.gf.DEFAULT_BASE_ID, first_counter=0, inject=None, pause=None,
            late_ms=2.0, progress=None, output=None)
        try:
            summary, _ = gear_hil.run_feed(feed, gear_hil.Profile(args.tin),
                                           gear_hil.Profile("0"), out=sys.stderr)
        finally:
            try:
                g.p.wait(10.0)
            except Exception:  # noqa: BLE001
                pass
            rc = g.stop()
        st = g.stats()
        if rc != 0 or st is None:
            print(g.text(), file=sys.stderr)
            return 1
        rows.append((rate, st, summary))
        print(g.text().split("gearc-hil-stats:")[0].rstrip(), file=sys.stderr)
    print(f"\nbench-hil: socketcand loopback, {args.seconds:g} s per rate, feed "
          f"{args.feed_rate:g} commands/s through python-can, rt={int(args.rt)}, "
          f"spin={args.spin_us} us")
    print(f"{'rate':>7s} {'ticks':>8s} {'overruns':>8s} {'jitter p50/p99/max us':>24s} "
          f"{'compute p50/p99/max us':>24s} {'rtt p50/p99/max ms':>22s} {'lost':>6s}")
    for rate, st, s in rows:
        j, c, r = st["jitter_us"], st["compute_us"], s["rtt_ms"]
        print(f"{rate:>5d}Hz {st['ticks']:>8d} {st['overruns']:>8d} "
              f"{j['p50']:>8.1f}/{j['p99']:>6.1f}/{j['max']:>8.1f} "
              f"{c['p50']:>8.1f}/{c['p99']:>6.1f}/{c['max']:>8.1f} "
              f"{r['p50']:>6.3f}/{r['p99']:>6.3f}/{r['max']:>7.3f} {s['lost_ticks']:>6d}")
    for rate, st, s in rows:
        if rate == 10000:
            print(f"target 0 overruns at 10 kHz: {'met' if st['overruns'] == 0 else 'MISSED'}"
                  f" ({st['overruns']})")
        if rate == 1000:
            print(f"target rtt p99 <= 2 ms at 1 kHz: "
                  f"{'met' if s['rtt_ms']['p99'] <= 2.0 else 'MISSED'} "
                  f"({s['rtt_ms']['p99']:.3f} ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
