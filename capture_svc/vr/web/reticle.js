// The fixed centre reticle: a small ring head-locked at kDistance_m in front of the viewer,
// drawn into every view of the XR WebGL layer (both eyes see it at the same point, so it
// fuses at that depth). Plain WebGL 1, no dependencies.
//
// draw(viewerPose, views, layer) is called once per XR frame; views' transforms and the
// viewer's are in the same reference space. Returns the number of views drawn.

const kDistance_m = 1.5;
const kInnerRadius_m = 0.012;   // about 0.46 deg
const kOuterRadius_m = 0.018;
const kSegments = 48;

const kVertexShader = `
attribute vec2 a_xy;
uniform mat4 u_clip_from_viewer;
void main() {
  gl_Position = u_clip_from_viewer * vec4(a_xy, -${kDistance_m.toFixed(3)}, 1.0);
}`;
const kFragmentShader = `
precision mediump float;
void main() { gl_FragColor = vec4(0.2, 1.0, 0.4, 0.9); }`;

// Column-major 4x4 of a rigid transform {position, orientation} (as XRRigidTransform).
export function matrixOf(position, q) {
  const { x, y, z, w } = q;
  return new Float32Array([
    1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0,
    2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0,
    2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0,
    position.x, position.y, position.z, 1,
  ]);
}

// Inverse of a rigid column-major 4x4: [R p]^-1 = [R^T, -R^T p].
export function rigidInverse(m) {
  const r = new Float32Array(16);
  for (let i = 0; i < 3; ++i) {
    for (let j = 0; j < 3; ++j) r[j * 4 + i] = m[i * 4 + j];
  }
  for (let i = 0; i < 3; ++i) {
    r[12 + i] = -(r[i] * m[12] + r[4 + i] * m[13] + r[8 + i] * m[14]);
  }
  r[15] = 1;
  return r;
}

export function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; ++c) {
    for (let r = 0; r < 4; ++r) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    throw new Error('reticle shader: ' + gl.getShaderInfoLog(shader));
  }
  return shader;
}

export class Reticle {
  constructor(gl) {
    this.gl = gl;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, kVertexShader));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, kFragmentShader));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error('reticle program: ' + gl.getProgramInfoLog(program));
    }
    this.program = program;
    this.a_xy = gl.getAttribLocation(program, 'a_xy');
    this.u_clip_from_viewer = gl.getUniformLocation(program, 'u_clip_from_viewer');
    const xy = [];
    for (let i = 0; i <= kSegments; ++i) {
      const a = (2 * Math.PI * i) / kSegments;
      xy.push(kOuterRadius_m * Math.cos(a), kOuterRadius_m * Math.sin(a));
      xy.push(kInnerRadius_m * Math.cos(a), kInnerRadius_m * Math.sin(a));
    }
    this.count = xy.length / 2;
    this.buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(xy), gl.STATIC_DRAW);
  }

  // Clears the layer (transparent in AR so passthrough shows) and draws the ring per view.
  draw(viewerPose, layer, transparent) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
    if (transparent) gl.clearColor(0, 0, 0, 0);
    else gl.clearColor(0.05, 0.05, 0.05, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.disable(gl.DEPTH_TEST);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.useProgram(this.program);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.enableVertexAttribArray(this.a_xy);
    gl.vertexAttribPointer(this.a_xy, 2, gl.FLOAT, false, 0, 0);
    const t = viewerPose.transform;
    const spaceFromViewer = matrixOf(t.position, t.orientation);
    let drawn = 0;
    for (const view of viewerPose.views) {
      const vp = layer.getViewport(view);
      if (!vp) continue;
      gl.viewport(vp.x, vp.y, vp.width, vp.height);
      const v = view.transform;
      const eyeFromSpace = rigidInverse(matrixOf(v.position, v.orientation));
      const clip = multiply(view.projectionMatrix, multiply(eyeFromSpace, spaceFromViewer));
      gl.uniformMatrix4fv(this.u_clip_from_viewer, false, clip);
      gl.drawArrays(gl.TRIANGLE_STRIP, 0, this.count);
      ++drawn;
    }
    return drawn;
  }
}
