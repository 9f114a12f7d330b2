#!/usr/bin/env node
// ONNX Runtime (CPU EP) peer for bench/peers/run_peers.py.
//
//   node ort_bench.js MODEL.onnx --input X.npy [--threads N] [--opt all|disabled] [--warmup W]
//        [--runs R] [--output-dir D] [--serve]
//
// Without --serve: warm up, time R runs, write outputs to D (if given), print one JSON line.
// With --serve the driver sends commands on stdin, one per line, and gets one JSON line back:
// "run K" (K timed runs), "save D" (write every output as D/<name>.npy), "quit". A long-lived
// process lets the driver interleave peers run by run without paying session creation again.
'use strict';
const fs = require('fs');
const path = require('path');
const readline = require('readline');
const ort = require('onnxruntime-node');
const npy = require('./npy');

function parse_args(argv) {
  const args = { threads: 1, opt: 'all', warmup: 3, runs: 10, output_dir: null, serve: false };
  const rest = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '--input') args.input = value();
    else if (a === '--threads') args.threads = parseInt(value(), 10);
    else if (a === '--opt') args.opt = value();
    else if (a === '--warmup') args.warmup = parseInt(value(), 10);
    else if (a === '--runs') args.runs = parseInt(value(), 10);
    else if (a === '--output-dir') args.output_dir = value();
    else if (a === '--serve') args.serve = true;
    else if (a.startsWith('--')) throw new Error(`unknown option ${a}`);
    else rest.push(a);
  }
  if (rest.length !== 1 || !args.input) throw new Error('usage: ort_bench.js MODEL.onnx --input X.npy [options]');
  if (!['all', 'disabled', 'basic', 'extended'].includes(args.opt)) throw new Error(`bad --opt ${args.opt}`);
  args.model = rest[0];
  return args;
}

function now_ms() {
  return Number(process.hrtime.bigint()) / 1e6;
}

class Peer {
  static async create(args) {
    const peer = new Peer();
    const t0 = now_ms();
    peer.session = await ort.InferenceSession.create(args.model, {
      executionProviders: ['cpu'],
      graphOptimizationLevel: args.opt,
      intraOpNumThreads: args.threads,
      interOpNumThreads: 1,
      executionMode: 'sequential',
    });
    peer.load_ms = now_ms() - t0;
    const x = npy.read(args.input);
    peer.feeds = { [peer.session.inputNames[0]]: new ort.Tensor('float32', x.data, x.shape) };
    const t1 = now_ms();
    for (let i = 0; i < args.warmup; ++i) await peer.session.run(peer.feeds);
    peer.warmup_ms = now_ms() - t1;
    return peer;
  }

  async time_runs(count) {
    const times = [];
    for (let i = 0; i < count; ++i) {
      const t = now_ms();
      await this.session.run(this.feeds);
      times.push(now_ms() - t);
    }
    return times;
  }

  async save(dir) {
    fs.mkdirSync(dir, { recursive: true });
    const out = await this.session.run(this.feeds);
    for (const name of Object.keys(out)) npy.write(path.join(dir, `${name}.npy`), out[name].data, out[name].dims);
    return Object.keys(out);
  }
}

function peak_rss_bytes() {
  return process.resourceUsage().maxRSS * 1024;  // maxRSS is in KiB
}

async function serve(peer) {
  const say = (obj) => process.stdout.write(JSON.stringify(obj) + '\n');
  say({ ready: true, load_ms: peer.load_ms, warmup_ms: peer.warmup_ms, version: ort.env.versions.common });
  const lines = readline.createInterface({ input: process.stdin });
  for await (const line of lines) {
    const [cmd, arg] = line.trim().split(/\s+/, 2);
    try {
      if (cmd === 'run') say({ times_ms: await peer.time_runs(parseInt(arg, 10)) });
      else if (cmd === 'save') say({ saved: await peer.save(arg) });
      else if (cmd === 'quit') { say({ peak_rss_bytes: peak_rss_bytes() }); break; }
      else say({ error: `unknown command '${cmd}'` });
    } catch (e) {
      say({ error: String(e && e.message || e) });
    }
  }
}

async function main() {
  const args = parse_args(process.argv.slice(2));
  const peer = await Peer.create(args);
  if (args.serve) return serve(peer);
  const times = await peer.time_runs(args.runs);
  if (args.output_dir) await peer.save(args.output_dir);
  const sorted = [...times].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  const median = sorted.length % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  console.log(JSON.stringify({ threads: args.threads, opt: args.opt, runs: args.runs, load_ms: peer.load_ms,
    median_ms: median, min_ms: sorted[0], peak_rss_bytes: peak_rss_bytes() }));
}

main().catch((e) => {
  process.stderr.write(`ort_bench: ${e && e.message || e}\n`);
  process.exit(1);
});
