// The playground page: the editor, the controls and the canvas. The worker (worker.js) does
// every computation; this script sends it the scene as you type (after a short pause), draws
// the rows it sends back and shows the command's message for a bad scene. A click on the
// picture asks for that pixel's ray tree.

const DEBOUNCE_MS = 250;

const editor = document.getElementById("editor");
const canvas = document.getElementById("canvas");
const context = canvas.getContext("2d");
const format = document.getElementById("format");
const variant = document.getElementById("variant");
const view = document.getElementById("view");
const errorBox = document.getElementById("error");
const statusLine = document.getElementById("status");
const pixelLine = document.getElementById("pixel");
const tree = document.getElementById("tree");
const sceneButtons = document.getElementById("scenes");
const fileLabel = document.getElementById("file");

const worker = new Worker("worker.js");

// The file the editor holds: its name decides how it is read (`.h` or `.toml`), and the
// command's messages start with it.
let fileName = "minray.h";
// Each request's number; replies to an older one are dropped.
let generation = 0;
let timer = null;
let chosen = null;
let started = 0;
let rendered = 0;

function setState(state) {
  document.body.dataset.state = state;
}

function choice() {
  return {
    format: Number(format.value),
    variant: Number(variant.value),
    view: view.value,
  };
}

function describe() {
  const formatName = format.options[format.selectedIndex].text;
  const variantName = variant.options[variant.selectedIndex].text;
  return `${formatName}, constant set: ${variantName}`;
}

function render() {
  clearTimeout(timer);
  generation += 1;
  chosen = choice();
  started = performance.now();
  setState("rendering");
  statusLine.textContent = "Rendering…";
  worker.postMessage({
    type: "render",
    generation,
    name: fileName,
    text: editor.value,
    ...chosen,
  });
}

function renderSoon() {
  clearTimeout(timer);
  timer = setTimeout(render, DEBOUNCE_MS);
}

worker.onmessage = ({ data }) => {
  if (data.generation !== generation) {
    return;
  }
  switch (data.type) {
    case "size":
      errorBox.hidden = true;
      errorBox.textContent = "";
      if (canvas.width !== data.width || canvas.height !== data.height) {
        canvas.width = data.width;
        canvas.height = data.height;
      }
      break;
    case "rows": {
      const pixels = new Uint8ClampedArray(data.rgba.buffer);
      context.putImageData(new ImageData(pixels, canvas.width, data.count), 0, data.first);
      statusLine.textContent = `Rendering… row ${data.first + data.count} of ${canvas.height}`;
      break;
    }
    case "done": {
      let text = `${canvas.width} × ${canvas.height}, ${describe()}: ${Math.round(
        data.milliseconds,
      )} ms in the worker.`;
      if (chosen.view === "difference") {
        text +=
          data.pixelsOff === 0
            ? " The same bytes as f64."
            : ` ${data.pixelsOff} pixels differ from f64, by up to ${data.max}.`;
        document.body.dataset.pixelsOff = String(data.pixelsOff);
        document.body.dataset.max = String(data.max);
      }
      statusLine.textContent = text;
      rendered += 1;
      document.body.dataset.renders = String(rendered);
      setState("rendered");
      break;
    }
    case "error":
      errorBox.textContent = data.message;
      errorBox.hidden = false;
      statusLine.textContent = "The scene was refused (the last picture is dimmed).";
      rendered += 1;
      document.body.dataset.renders = String(rendered);
      setState("error");
      break;
    case "tree":
      pixelLine.textContent = `pixel (${data.x}, ${data.y})`;
      pixelLine.dataset.x = String(data.x);
      pixelLine.dataset.y = String(data.y);
      tree.textContent = data.text;
      tree.classList.toggle("refused", Boolean(data.refused));
      document.body.dataset.trees = String(Number(document.body.dataset.trees || 0) + 1);
      break;
    default:
      break;
  }
};

canvas.addEventListener("click", (event) => {
  if (document.body.dataset.state === "error" || document.body.dataset.state === "loading") {
    return;
  }
  const box = canvas.getBoundingClientRect();
  const x = Math.floor(((event.clientX - box.left) * canvas.width) / box.width);
  const y = Math.floor(((event.clientY - box.top) * canvas.height) / box.height);
  if (x < 0 || y < 0 || x >= canvas.width || y >= canvas.height) {
    return;
  }
  const { format: f, variant: v } = choice();
  worker.postMessage({ type: "explain", generation, x, y, format: f, variant: v });
});

editor.addEventListener("input", renderSoon);
for (const control of [format, variant, view]) {
  control.addEventListener("change", render);
}

async function open(name) {
  const response = await fetch(`scenes/${name}`);
  if (!response.ok) {
    throw new Error(`scenes/${name}: ${response.status} ${response.statusText}`);
  }
  editor.value = await response.text();
  fileName = name;
  fileLabel.textContent = name;
  for (const button of sceneButtons.querySelectorAll("button")) {
    button.setAttribute("aria-pressed", String(button.dataset.name === name));
  }
  render();
}

async function start() {
  const response = await fetch("scenes.json");
  const names = response.ok ? await response.json() : [];
  for (const name of names) {
    const button = document.createElement("button");
    button.type = "button";
    button.textContent = name;
    button.dataset.name = name;
    button.addEventListener("click", () => open(name));
    sceneButtons.append(button);
  }
  // The lecture's scene first.
  await open(names.includes("minray.h") ? "minray.h" : names[0]);
}

start().catch((e) => {
  errorBox.textContent = String(e);
  errorBox.hidden = false;
  setState("error");
});
