// texmesh-three: the browser runtime of TEXMESH_adaptive_streaming.
export { TexmeshPlugin } from './texmesh_plugin.js';
export { TexmeshStream, EXTENSION } from './texmesh_stream.js';
export { TexmeshScheduler, loadSchedulerModule } from './scheduler.js';
export { spliceJpeg, targetScale } from './tiled_texture_target.js';
