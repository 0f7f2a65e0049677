// EgoMI VR capture page (ES module, no build step). Wire protocol: capture_svc/vr/README.md.
//
//  - Websocket to ws(s)://<this host>/ws, reconnected with backoff (0.25 s doubling to 2 s)
//    whenever it drops; pings are answered at once with performance.now().
//  - "Enter" requests an immersive-ar session (passthrough) or, where AR is not offered,
//    immersive-vr; reference space 'local-floor', else 'local'.
//  - Every XR frame: viewer pose, both controllers' grip poses and gamepads, the frame's
//    predicted display time, sent as one {type:"frame"} message (frames are counted even
//    when the socket is down or backed up, so seq gaps show what was lost).
//  - The centre reticle is drawn head-locked on the WebGL layer (reticle.js).
//
// Test hook: ?xr=fake loads ./fake-xr.js first (a stand-in navigator.xr, present only in
// the test's copy of the page).

import { Reticle } from './reticle.js';

const params = new URLSearchParams(location.search);
if (params.get('xr') === 'fake') await import('./fake-xr.js');

const kMaxBufferedBytes = 256 * 1024;  // beyond this, frames are dropped (counted by seq)
const enterButton = document.getElementById('enter');
const statusText = document.getElementById('status');

const state = {
  ws: null,
  wsState: 'connecting',
  backoff_ms: 250,
  session: null,
  mode: '',
  space: null,
  spaceName: '',
  seq: 0,
  sent: 0,
  dropped: 0,
  reticleViews: 0,
  lastError: '',
};
window.egomiVr = state;  // for debugging from the browser console and tests

function socketUrl() {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}/ws`;
}

function send(message) {
  const ws = state.ws;
  if (!ws || ws.readyState !== WebSocket.OPEN || ws.bufferedAmount > kMaxBufferedBytes) return false;
  ws.send(JSON.stringify(message));
  return true;
}

function connect() {
  state.wsState = 'connecting';
  const ws = new WebSocket(socketUrl());
  state.ws = ws;
  ws.onopen = () => {
    state.wsState = 'open';
    state.backoff_ms = 250;
    send({
      type: 'hello',
      user_agent: navigator.userAgent,
      time_origin_ms: performance.timeOrigin,
      session: state.session ? state.mode : 'none',
    });
  };
  ws.onmessage = (event) => {
    let m;
    try {
      m = JSON.parse(event.data);
    } catch (e) {
      return;
    }
    if (m.type === 'ping') {
      send({ type: 'pong', id: m.id, t_page_ms: performance.now() });
    } else if (m.type === 'error') {
      state.lastError = `${m.reason}: ${m.detail}`;
      console.warn('capture_vr rejected a message:', state.lastError);
    }
  };
  ws.onclose = () => {
    if (state.ws !== ws) return;
    state.wsState = 'closed';
    state.ws = null;
    setTimeout(connect, state.backoff_ms);
    state.backoff_ms = Math.min(2 * state.backoff_ms, 2000);
  };
  ws.onerror = () => {};  // onclose follows
}

function poseJson(pose) {
  if (!pose) return { tracked: false };
  const p = pose.transform.position;
  const q = pose.transform.orientation;
  return {
    tracked: true,
    emulated: !!pose.emulatedPosition,
    p: [p.x, p.y, p.z],
    q: [q.x, q.y, q.z, q.w],
  };
}

function clamp01(v) {
  return Number.isFinite(v) ? Math.min(1, Math.max(0, v)) : 0;
}

function controllerJson(frame, source) {
  const grip = source.gripSpace ? frame.getPose(source.gripSpace, state.space) : null;
  const out = poseJson(grip);
  const gp = source.gamepad;
  if (gp) {
    let buttons = 0;
    gp.buttons.forEach((b, i) => {
      if (i < 32 && b.pressed) buttons = (buttons | (1 << i)) >>> 0;
    });
    const axis = (i) => (i < gp.axes.length && Number.isFinite(gp.axes[i]) ? Math.min(1, Math.max(-1, gp.axes[i])) : 0);
    out.gamepad = {
      trigger: clamp01(gp.buttons[0] ? gp.buttons[0].value : 0),
      squeeze: clamp01(gp.buttons[1] ? gp.buttons[1].value : 0),
      buttons,
      thumbstick: [axis(2), axis(3)],
    };
  }
  return out;
}

function onXrFrame(time, frame) {
  const session = frame.session;
  session.requestAnimationFrame(onXrFrame);
  const viewer = frame.getViewerPose(state.space);
  const message = {
    type: 'frame',
    seq: state.seq++,
    t_display_ms: frame.predictedDisplayTime ?? time,
    t_sent_ms: 0,
    space: state.spaceName,
    head: poseJson(viewer),
    left: null,
    right: null,
  };
  for (const source of session.inputSources) {
    if (source.handedness === 'left' || source.handedness === 'right') {
      message[source.handedness] = controllerJson(frame, source);
    }
  }
  const layer = session.renderState.baseLayer;
  if (state.reticle && layer && viewer) {
    state.reticleViews += state.reticle.draw(viewer, layer, state.mode === 'immersive-ar');
  }
  message.t_sent_ms = performance.now();
  if (send(message)) ++state.sent;
  else ++state.dropped;
}

async function startSession() {
  enterButton.disabled = true;
  try {
    const session = await navigator.xr.requestSession(state.mode, { optionalFeatures: ['local-floor'] });
    state.session = session;
    session.addEventListener('end', () => {
      state.session = null;
      send({ type: 'session', state: 'ended' });
      enterButton.disabled = false;
    });
    const canvas = document.getElementById('gl');
    const gl = canvas.getContext('webgl', { xrCompatible: true, alpha: true, antialias: true });
    if (gl) {
      if (gl.makeXRCompatible) await gl.makeXRCompatible();
      session.updateRenderState({ baseLayer: new XRWebGLLayer(session, gl) });
      try {
        state.reticle = new Reticle(gl);
      } catch (e) {
        state.lastError = String(e);
      }
    } else {
      state.lastError = 'no WebGL: streaming without the reticle';
    }
    try {
      state.space = await session.requestReferenceSpace('local-floor');
      state.spaceName = 'local-floor';
    } catch (e) {
      state.space = await session.requestReferenceSpace('local');
      state.spaceName = 'local';
    }
    send({ type: 'session', state: 'started', mode: state.mode, space: state.spaceName,
           blend: session.environmentBlendMode || '' });
    session.requestAnimationFrame(onXrFrame);
  } catch (e) {
    state.lastError = `could not start ${state.mode}: ${e}`;
    enterButton.disabled = false;
  }
}

async function chooseMode() {
  if (!navigator.xr) {
    enterButton.textContent = 'WebXR unavailable (needs https or localhost)';
    return;
  }
  const ar = await navigator.xr.isSessionSupported('immersive-ar').catch(() => false);
  const vr = ar ? false : await navigator.xr.isSessionSupported('immersive-vr').catch(() => false);
  if (!ar && !vr) {
    enterButton.textContent = 'No immersive session offered';
    return;
  }
  state.mode = ar ? 'immersive-ar' : 'immersive-vr';
  enterButton.textContent = ar ? 'Enter AR (passthrough)' : 'Enter VR';
  enterButton.disabled = false;
}

function showStatus() {
  statusText.textContent =
    `socket: ${state.wsState}\nsession: ${state.session ? state.mode + ' / ' + state.spaceName : 'none'}\n` +
    `frames sent: ${state.sent}, dropped: ${state.dropped}\n` + (state.lastError ? `last error: ${state.lastError}` : '');
}

enterButton.addEventListener('click', startSession);
connect();
setInterval(showStatus, 500);
await chooseMode();
