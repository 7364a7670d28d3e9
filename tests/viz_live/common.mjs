// What both checks of tests/viz_live share: --key value arguments, a failure list, a guard
// that ends a check which hangs.
export function parseArgs(argv = process.argv.slice(2)) {
  const args = {};
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i].startsWith("--")) args[argv[i].slice(2)] = argv[i + 1];
  }
  return args;
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// fail(what) records and prints a failure; finish() exits 0 or 1 with a verdict line.
export function checker(name, timeoutMs) {
  const started = Date.now();
  const failures = [];
  const guard = setTimeout(() => {
    console.error(`${name}: FAIL: not done within ${timeoutMs / 1000} s`);
    process.exit(1);
  }, timeoutMs);
  return {
    started,
    left: () => timeoutMs - (Date.now() - started),
    fail(what) {
      failures.push(what);
      console.error(`${name}: FAIL: ${what}`);
    },
    finish() {
      clearTimeout(guard);
      if (failures.length) {
        console.error(`${name}: ${failures.length} failure(s)`);
        process.exit(1);
      }
      console.log(`${name}: PASS in ${((Date.now() - started) / 1000).toFixed(1)} s`);
      process.exit(0);
    },
  };
}
