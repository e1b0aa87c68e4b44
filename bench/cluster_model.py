#!/usr/bin/env python3
"""The cluster model of bench/README.md ("MPI"): predicted time and efficiency of one distributed
loop of n closed-loop runs (docs/cluster.md's scheme) on P ranks of T threads, from the per-run
costs measured here (build/bench/cluster_costs) and a network's latency and bandwidth.

  T_P = n t_run / (P T)                      the runs
      + ceil(g / T) t_run_max                the tail: the last chunks (one grain, g = 8 runs)
      + ln2(P) alpha                         the agreement (MPI_Allreduce)
      + (K / P) (2 alpha + t_poll)           waiting for chunks; K = 2P (1 + ln(n / (2 P g)))
      + K t_serve / P_concurrent             (rank 0 serves the requests one at a time)
      + (P - 1) alpha + n b / beta           the outcomes to every rank (ring MPI_Allgatherv)
      + (n / P) t_enc + n t_dec              encoding one's own, decoding every outcome
  E_P = n t_run / (P T T_P)

usage: cluster_model.py [--n 1e6] [--t-run S] [--t-run-max S] [--bytes B] [--enc NS] [--dec NS]
                        [--threads T] [--poll US]"""
import argparse
import math

ap = argparse.ArgumentParser()
ap.add_argument("--n", type=float, default=1e6, help="runs in the loop (a 100^3 grid)")
ap.add_argument("--t-run", type=float, required=True, help="CPU seconds per run (cluster_costs)")
ap.add_argument("--t-run-max", type=float, default=None, help="CPU seconds of the longest run (default 2 t_run)")
ap.add_argument("--bytes", type=float, default=86.0, help="bytes per outcome (cluster_costs)")
ap.add_argument("--enc", type=float, default=50.0, help="ns to encode one outcome (cluster_costs)")
ap.add_argument("--dec", type=float, default=100.0, help="ns to decode one outcome (cluster_costs)")
ap.add_argument("--threads", type=int, default=1, help="threads per rank")
ap.add_argument("--poll", type=float, default=60.0, help="us: the server's poll sleep as measured here")
ap.add_argument("--serve", type=float, default=5.0, help="us: rank 0's time to answer one request")
a = ap.parse_args()
t_max = a.t_run_max if a.t_run_max else 2 * a.t_run
g = 8
networks = {"InfiniBand HDR (1.5 us, 12 GB/s)": (1.5e-6, 12e9), "10 GbE TCP (30 us, 1.1 GB/s)": (30e-6, 1.1e9)}

print(f"n = {a.n:.3g} runs of {a.t_run * 1e3:.3g} ms CPU (longest {t_max * 1e3:.3g} ms), {a.threads} thread(s) "
      f"per rank, {a.bytes:.0f} bytes per outcome, encode {a.enc:.0f} ns, decode {a.dec:.0f} ns")
for net, (alpha, beta) in networks.items():
    print(f"\n{net}")
    print(f"{'P':>6} {'runs':>10} {'tail':>8} {'chunks':>8} {'gather':>8} {'en/dec':>8} {'T_P':>10} {'E_P':>6}")
    for P in (1, 2, 3, 64, 1024, 8192, 65536):
        T = a.threads
        runs = a.n * a.t_run / (P * T)
        if P == 1:
            print(f"{P:>6} {runs:>10.4g} {'-':>8} {'-':>8} {'-':>8} {'-':>8} {runs:>10.4g} {1.0:>6.3f}")
            continue
        K = 2 * P * (1 + max(0.0, math.log(a.n / (2 * P * g))))
        tail = math.ceil(g / T) * t_max
        agree = math.log2(P) * alpha
        chunks = K / P * (2 * alpha + a.poll * 1e-6) + K * a.serve * 1e-6 / P
        gather = (P - 1) * alpha + a.n * (a.bytes + 16 * K / a.n) / beta
        codec = a.n / P * a.enc * 1e-9 + a.n * a.dec * 1e-9
        total = runs + tail + agree + chunks + gather + codec
        eff = a.n * a.t_run / (P * T * total)
        print(f"{P:>6} {runs:>10.4g} {tail:>8.3g} {chunks:>8.3g} {gather:>8.3g} {codec:>8.3g} {total:>10.4g} {eff:>6.3f}")
