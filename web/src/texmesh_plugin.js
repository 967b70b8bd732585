// TexmeshPlugin: TEXMESH_adaptive_streaming for three.js's GLTFLoader.
//   loader.register((parser) => new TexmeshPlugin(parser, { renderer, timeLimit: 10 }));
// GLTFLoader shows the core as it always does (the first frame needs nothing else); after the root is
// built, the plugin streams the tiles by the deadline with the CLI's own scheduler, in place.
import { EXTENSION, TexmeshStream } from './texmesh_stream.js';

const DEFAULTS = {
  timeLimit: 10, // seconds from the plugin's creation (the load's start) to the last texel
  policy: 'progressive', // the CLI's policies: progressive (the bundle's stream; without one, rd), rd, deadline, paper, smoothed, equal, static
  level: null, // the level to refine to (null: the coarsest whose error projects below pixelThreshold)
  camera: null, // the page's camera, for the level choice (null: a view framing the model)
  pixelThreshold: 1, // pixels of geometric error the view may show
  meshShare: 0.5, // at most this share of the time left after the core goes to geometry
  refineTimeLimit: 5, // seconds a finer level may take once the camera comes closer after the stream
  beta0: null, // bytes per second to plan with (null: measured from the core's own download)
  memoryBudget: 0, // bytes the full-size textures may take on the GPU (0: no budget but maxTextureSize)
  wasmOptions: {}, // passed to the WebAssembly module's factory (wasmBinary, locateFile)
};

export class TexmeshPlugin {
  /** @param {object} parser GLTFLoader's parser @param {object} options DEFAULTS plus renderer and the on* events */
  constructor(parser, options = {}) {
    if (!options.renderer) throw new Error('TexmeshPlugin needs options.renderer (a THREE.WebGLRenderer)');
    this.name = EXTENSION;
    this.parser = parser;
    this.options = { ...DEFAULTS, ...options };
    this.startedAt = options.startedAt ?? performance.now();
    this.stream = null;
  }

  // Not awaited: GLTFLoader hands the core to the page at once, the stream refines it afterwards.
  afterRoot(gltf) {
    if (!this.parser.json.extensions?.[EXTENSION]) return null;
    this.stream = new TexmeshStream({ ...this.options, parser: this.parser, gltf, startedAt: this.startedAt });
    gltf.userData.texmesh = this.stream;
    // Nothing of the stream is fetched before the page's first frame of the core: it starts a frame later.
    const start = () => this.stream.run().catch(() => {}); // failures are reported through onError
    if (typeof requestAnimationFrame === 'function') requestAnimationFrame(() => setTimeout(start, 0));
    else start();
    return null;
  }

  dispose() {
    this.stream?.dispose();
  }
}
