// Test-only stand-in for navigator.xr, loaded by the page with ?xr=fake (vr_browser_test
// copies it next to the page). It offers immersive-ar, produces XR frames at 72 Hz from
// timers, with known poses and gamepads that depend on the frame number n (the formulas
// the test checks, in OpenXR convention, metres):
//   viewer  p = (0.1 + 0.001 n, 1.6, -0.2), q = yaw 0.3 rad about +y
//   left    p = (-0.2, 1.1, -0.4), q = -0.5 rad about +x; trigger (n % 50) / 50, squeeze 0.25
//   right   p = (0.2, 1.1, -0.4),  q = 0.4 rad about +z;  trigger 1 - (n % 50) / 50, squeeze 0.75
//   buttons: left bit 0 when its trigger > 0.5, bit 4 always; right bit 5 always;
//   axes [0, 0, 0.5, -0.25] (thumbstick x 0.5 right, y -0.25 = forward in WebXR)
//   predictedDisplayTime = performance.now() + 20 ms
// ?fake_frames=N stops producing frames after N (the page goes silent). After frame 10 it
// reads back the canvas and logs "fake-xr: reticle ok|missing ..." or "fake-xr: no webgl".
// It clicks the page's enter button once the page has chosen its mode.

const params = new URLSearchParams(location.search);
const maxFrames = Number(params.get('fake_frames') || 0);
const kPeriod_ms = 1000 / 72;

function quat(axis, angle) {
  const s = Math.sin(angle / 2);
  return { x: axis[0] * s, y: axis[1] * s, z: axis[2] * s, w: Math.cos(angle / 2) };
}
function transform(p, q) {
  return { position: { x: p[0], y: p[1], z: p[2], w: 1 }, orientation: q };
}
function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2);
  const nf = 1 / (near - far);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
}

let glContext = null;

class FakeXRWebGLLayer {
  constructor(session, gl) {
    glContext = gl;
    // A headset-like resolution, so that the reticle covers whole pixels.
    gl.canvas.width = 1600;
    gl.canvas.height = 800;
    this.framebuffer = null;  // the canvas' default framebuffer
    this.framebufferWidth = gl.drawingBufferWidth;
    this.framebufferHeight = gl.drawingBufferHeight;
  }
  getViewport() {
    return { x: 0, y: 0, width: this.framebufferWidth, height: this.framebufferHeight };
  }
}

function gamepad(trigger, squeeze, buttonBits) {
  const buttons = [];
  for (let i = 0; i < 7; ++i) {
    const value = i === 0 ? trigger : i === 1 ? squeeze : (buttonBits >> i) & 1;
    const pressed = i === 0 ? trigger > 0.5 : i === 1 ? squeeze > 0.5 : ((buttonBits >> i) & 1) === 1;
    buttons.push({ value, pressed, touched: pressed });
  }
  return { mapping: 'xr-standard', buttons, axes: [0, 0, 0.5, -0.25] };
}

class FakeSession extends EventTarget {
  constructor(mode) {
    super();
    this.mode = mode;
    this.environmentBlendMode = mode === 'immersive-ar' ? 'alpha-blend' : 'opaque';
    this.renderState = { baseLayer: null };
    this.callbacks = [];
    this.n = 0;
    this.left = { handedness: 'left', gripSpace: { side: 'left' }, targetRaySpace: {}, gamepad: null };
    this.right = { handedness: 'right', gripSpace: { side: 'right' }, targetRaySpace: {}, gamepad: null };
    this.inputSources = [this.left, this.right];
    this.timer = setInterval(() => this.tick(), kPeriod_ms);
  }
  updateRenderState(state) {
    Object.assign(this.renderState, state);
  }
  async requestReferenceSpace(type) {
    return { type };
  }
  requestAnimationFrame(cb) {
    this.callbacks.push(cb);
    return this.callbacks.length;
  }
  async end() {
    clearInterval(this.timer);
    this.dispatchEvent(new Event('end'));
  }
  tick() {
    if (maxFrames > 0 && this.n >= maxFrames) {
      clearInterval(this.timer);
      console.log(`fake-xr: stopped after ${this.n} frames`);
      return;
    }
    const n = this.n++;
    const k = (n % 50) / 50;
    this.left.gamepad = gamepad(k, 0.25, (k > 0.5 ? 1 : 0) | (1 << 4));
    this.right.gamepad = gamepad(1 - k, 0.75, 1 << 5);
    const now = performance.now();
    const head = transform([0.1 + 0.001 * n, 1.6, -0.2], quat([0, 1, 0], 0.3));
    const grips = {
      left: transform([-0.2, 1.1, -0.4], quat([1, 0, 0], -0.5)),
      right: transform([0.2, 1.1, -0.4], quat([0, 0, 1], 0.4)),
    };
    const frame = {
      session: this,
      predictedDisplayTime: now + 20,
      getViewerPose: () => ({
        transform: head,
        emulatedPosition: false,
        views: [{ eye: 'none', transform: head, projectionMatrix: perspective(1.6, 2, 0.1, 100) }],
      }),
      getPose: (space) => ({ transform: grips[space.side], emulatedPosition: false }),
    };
    const callbacks = this.callbacks;
    this.callbacks = [];
    for (const cb of callbacks) cb(now, frame);
    if (n === 10) checkReticle();
  }
}

function checkReticle() {
  const gl = glContext;
  if (!gl) {
    console.log('fake-xr: no webgl');
    return;
  }
  const w = gl.drawingBufferWidth;
  const h = gl.drawingBufferHeight;
  const px = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let count = 0;
  let sx = 0;
  let sy = 0;
  for (let y = 0; y < h; ++y) {
    for (let x = 0; x < w; ++x) {
      const i = 4 * (y * w + x);
      if (px[i + 1] > 128 && px[i] < 128) {
        ++count;
        sx += x;
        sy += y;
      }
    }
  }
  const c = 4 * (Math.floor(h / 2) * w + Math.floor(w / 2));
  const centreClear = px[c + 1] < 64;
  const cx = count ? sx / count : -1;
  const cy = count ? sy / count : -1;
  const centred = Math.abs(cx - (w - 1) / 2) < 2 && Math.abs(cy - (h - 1) / 2) < 2;
  const ok = count > 0 && centreClear && centred;
  console.log(`fake-xr: reticle ${ok ? 'ok' : 'missing'} green_px=${count} centroid=(${cx.toFixed(1)},${cy.toFixed(1)}) ` +
              `of ${w}x${h} centre_clear=${centreClear}`);
}

const fakeXr = {
  async isSessionSupported(mode) {
    return mode === 'immersive-ar' || mode === 'immersive-vr';
  },
  async requestSession(mode) {
    return new FakeSession(mode);
  },
};

Object.defineProperty(navigator, 'xr', { value: fakeXr, configurable: true });
// The real makeXRCompatible waits for an XR device, which headless chromium never has.
for (const ctx of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
  if (ctx) ctx.prototype.makeXRCompatible = async function makeXRCompatible() {};
}
window.XRWebGLLayer = FakeXRWebGLLayer;

const clicker = setInterval(() => {
  const button = document.getElementById('enter');
  if (button && !button.disabled) {
    clearInterval(clicker);
    button.click();
  }
}, 20);
console.log('fake-xr: installed');
