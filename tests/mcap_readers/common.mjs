// What check.mjs and check_recording.mjs share: the check tally, fzstd as @mcap/core's zstd
// handler, and a random-access readable over a file for McapIndexedReader.
import { open } from "node:fs/promises";

import { decompress as zstdDecompress } from "fzstd";

export const tally = { checks: 0, failures: 0 };

export function check(ok, what) {
  tally.checks += 1;
  if (!ok) {
    tally.failures += 1;
    if (tally.failures <= 40) console.error(`FAIL: ${what}`);
    if (tally.failures === 41) console.error("FAIL: ... (further failures counted, not printed)");
  }
}

export const decompressHandlers = {
  zstd: (buffer, size) => zstdDecompress(buffer, new Uint8Array(Number(size))),
};

// A random-access readable over a file, as McapIndexedReader wants it (close readable.handle).
export async function fileReadable(file) {
  const handle = await open(file, "r");
  const { size } = await handle.stat();
  return {
    handle,
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) throw new Error(`short read at ${offset}`);
      return buffer;
    },
  };
}
