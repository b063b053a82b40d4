// The playground's worker: holds the WebAssembly module (cardray_web.wasm, built from
// wasm/) and renders the scene a few rows at a time, posting each batch to the page, so the
// page never waits on a render. A newer render request stops an older one between batches.
//
// Messages in:  {type: "render", generation, name, text, format, variant, view}
//               {type: "explain", generation, x, y, format, variant}
// Messages out: {type: "size", generation, width, height}
//               {type: "rows", generation, first, count, rgba}
//               {type: "done", generation, milliseconds, pixelsOff, max}
//               {type: "error", generation, message}
//               {type: "tree", generation, x, y, text}
// The module's functions and their protocol are described in wasm/src/exports.rs.

"use strict";

// Rows per call: small enough that a newer request waits little, large enough that the
// calls cost nothing next to the rendering.
const ROWS_PER_BATCH = 4;

const encoder = new TextEncoder();
const decoder = new TextDecoder();

let wasm = null;
const ready = WebAssembly.instantiateStreaming(fetch("cardray_web.wasm"), {}).then(
  (result) => {
    wasm = result.instance.exports;
  },
);

// The newest render request: an older render stops at its next batch.
let latest = 0;

// Lets the worker read its messages between batches without the clamping of setTimeout.
const channel = new MessageChannel();
const waiting = [];
channel.port1.onmessage = () => waiting.shift()();
function pause() {
  return new Promise((resolve) => {
    waiting.push(resolve);
    channel.port2.postMessage(null);
  });
}

// Writes `bytes` into the module's input buffer.
function input(bytes) {
  const pointer = wasm.cardray_input(bytes.length) >>> 0;
  new Uint8Array(wasm.memory.buffer, pointer, bytes.length).set(bytes);
}

// A copy of the module's output buffer (the memory may move at the next call).
function output() {
  const pointer = wasm.cardray_output() >>> 0;
  const length = wasm.cardray_output_len() >>> 0;
  return new Uint8Array(wasm.memory.buffer, pointer, length).slice();
}

// Loads the scene; `null`, or the command's message.
function load(name, text) {
  const nameBytes = encoder.encode(name);
  const textBytes = encoder.encode(text);
  const both = new Uint8Array(nameBytes.length + textBytes.length);
  both.set(nameBytes);
  both.set(textBytes, nameBytes.length);
  input(both);
  return wasm.cardray_load(nameBytes.length) === 0 ? null : decoder.decode(output());
}

async function render(request) {
  const { generation, format, variant, view } = request;
  const started = performance.now();
  const refused = load(request.name, request.text);
  if (refused !== null) {
    postMessage({ type: "error", generation, message: refused });
    return;
  }
  const width = wasm.cardray_width();
  const height = wasm.cardray_height();
  postMessage({ type: "size", generation, width, height });
  let pixelsOff = 0;
  let max = 0;
  for (let first = 0; first < height; first += ROWS_PER_BATCH) {
    const count = Math.min(ROWS_PER_BATCH, height - first);
    const status =
      view === "difference"
        ? wasm.cardray_difference(first, count, format, variant)
        : wasm.cardray_render(first, count, format, variant);
    if (status !== 0) {
      postMessage({ type: "error", generation, message: decoder.decode(output()) });
      return;
    }
    if (view === "difference") {
      pixelsOff += wasm.cardray_difference_pixels();
      max = Math.max(max, wasm.cardray_difference_max());
    }
    const rgba = output();
    postMessage({ type: "rows", generation, first, count, rgba }, [rgba.buffer]);
    await pause();
    if (generation !== latest) {
      return;
    }
  }
  const milliseconds = performance.now() - started;
  postMessage({ type: "done", generation, milliseconds, pixelsOff, max });
}

function explain(request) {
  const { generation, x, y, format, variant } = request;
  const status = wasm.cardray_explain(x, y, format, variant);
  const text = decoder.decode(output());
  if (status === 0) {
    postMessage({ type: "tree", generation, x, y, text });
  } else {
    postMessage({ type: "tree", generation, x, y, text, refused: true });
  }
}

onmessage = async ({ data }) => {
  if (data.type === "render") {
    latest = data.generation;
  }
  try {
    await ready;
  } catch (e) {
    postMessage({
      type: "error",
      generation: data.generation,
      message: `the module did not load: ${e}`,
    });
    return;
  }
  if (data.type === "render") {
    if (data.generation === latest) {
      await render(data);
    }
  } else if (data.type === "explain") {
    explain(data);
  }
};
