// Parallax Lab's real-client test, the browser side (tests/web/README.md). For each case named in
// ?cases=a,b,c it loads nothing but what `plab export --format glsl-es --data` wrote under
// /export/NAME/: the fragment shader (shader.frag), its side file (shader.frag.json: the uniform
// values) and the data folder (data/manifest.json: textures, mesh, camera); or, where the case has
// a function.frag (`--function --format glsl-es`), that function inside a material of its own. three.js draws the mesh
// with that shader through WebGL2 into an RGBA8 target at the preset's size; the pixels (row 0 at
// the top) go back to run.mjs as base64. Any error, WebGL2 missing among them, is posted instead.
import * as THREE from 'three';
import { EXRLoader } from 'three/addons/loaders/EXRLoader.js';

// The client's own vertex stage: the mesh's attributes as the manifest lists them, the varyings
// the exported fragment shader reads, the camera's view-projection from the manifest.
// three.js writes the #version line itself (glslVersion GLSL3), ahead of its own #defines.
const vertexShader = `precision highp float;
in vec3 position;
in vec3 normal;
in vec2 uv;
in vec3 dpdu;
in vec3 dpdv;
uniform mat4 uClientViewProjection;
out vec3 vWorldPos;
out vec3 vNormal;
out vec2 vUv;
out vec3 vDpdu;
out vec3 vDpdv;
void main() {
    vWorldPos = position;
    vNormal = normal;
    vUv = uv;
    vDpdu = dpdu;
    vDpdv = dpdv;
    gl_Position = uClientViewProjection * vec4(position, 1.0);
}
`;

async function post(body) {
    await fetch('/result', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
}

async function fetchOk(url) {
    const r = await fetch(url);
    if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
    return r;
}

const wraps = { repeat: THREE.RepeatWrapping, clamp_to_edge: THREE.ClampToEdgeWrapping };
const filters = {
    linear: THREE.LinearFilter,
    nearest: THREE.NearestFilter,
    linear_mipmap_linear: THREE.LinearMipmapLinearFilter,
};

// An EXR of the manifest as a float DataTexture. EXRLoader puts the file's last scanline first;
// the manifest's convention is scanline 0 at v = 0, the texture's first row, so the rows are put
// back in file order.
async function exrTexture(base, entry) {
    if (entry.mipmaps === 'files') throw new Error(`${entry.name}: a mip chain in files (filter_reads) is not loaded by this client`);
    const loader = new EXRLoader();
    loader.setDataType(THREE.FloatType);
    const single = entry.format === 'R32F';
    loader.setOutputFormat(single ? THREE.RedFormat : THREE.RGBAFormat);
    const parsed = loader.parse(await (await fetchOk(base + entry.file)).arrayBuffer());
    const { width, height } = parsed;
    const channels = single ? 1 : 4;
    const row = width * channels;
    const data = new Float32Array(parsed.data.length);
    for (let y = 0; y < height; ++y) data.set(parsed.data.subarray((height - 1 - y) * row, (height - y) * row), y * row);
    const tex = new THREE.DataTexture(data, width, height, single ? THREE.RedFormat : THREE.RGBAFormat, THREE.FloatType);
    tex.wrapS = wraps[entry.wrap[0]];
    tex.wrapT = wraps[entry.wrap[1]];
    tex.magFilter = entry.filter === 'nearest' ? THREE.NearestFilter : THREE.LinearFilter;
    tex.minFilter = filters[entry.filter];
    tex.generateMipmaps = entry.mipmaps === 'generate';
    tex.flipY = false;
    tex.colorSpace = THREE.NoColorSpace;
    tex.needsUpdate = true;
    return tex;
}

async function volumeTexture(base, entry) {
    const data = new Float32Array(await (await fetchOk(base + entry.file)).arrayBuffer());
    const tex = new THREE.Data3DTexture(data, entry.width, entry.height, entry.depth);
    tex.format = THREE.RedFormat;
    tex.type = THREE.FloatType;
    tex.wrapS = wraps[entry.wrap[0]];
    tex.wrapT = wraps[entry.wrap[1]];
    tex.wrapR = wraps[entry.wrap[2]];
    tex.minFilter = tex.magFilter = THREE.LinearFilter;
    tex.unpackAlignment = 1;
    tex.needsUpdate = true;
    return tex;
}

// A uniform-block member's value as the side file gives it ("default"), as three.js sets it.
function uniformValue(member) {
    const v = member.default;
    if (member.type === 'vec3') return new THREE.Vector3(v[0], v[1], v[2]);
    if (member.type === 'mat4') return new THREE.Matrix4().fromArray(v);  // column-major, as stored
    if (typeof v === 'boolean') return v ? 1 : 0;
    return v;
}

// A function case (function.frag beside the data: plab export --function --format glsl-es): the
// client's own material around plabShiftedUv, as an engine's would be: its textures passed as the
// function's first parameters (named in the file's header), E from its own varyings, the albedo
// read at the shifted uv and written sRGB-encoded, no lighting (the preset has none).
function functionMaterialShader(chunk, manifest) {
    const signature = chunk.match(/\/\/   vec2 plabShiftedUv\(([^)]*)\)/);
    if (!signature) throw new Error('function.frag: no plabShiftedUv signature in its header');
    const textures = [];
    for (const param of signature[1].split(',').map((p) => p.trim())) {
        const m = param.match(/^(?:highp\s+|mediump\s+|lowp\s+)?(\w*sampler\w+)\s+(\w+)$/);
        if (!m) break;
        textures.push({ type: m[1], name: m[2] });
    }
    const eye = manifest.camera.orthographic ? 'uClientViewToEye' : 'normalize(uClientEye - vWorldPos)';
    return chunk + `
${textures.map((t) => `uniform highp ${t.type} ${t.name};`).join('\n')}
uniform highp sampler2D uAlbedo;
uniform vec3 uClientEye;
uniform vec3 uClientViewToEye;
in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vUv;
in vec3 vDpdu;
in vec3 vDpdv;
layout(location = 0) out vec4 oColor;
vec3 clientSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
    vec2 dx = dFdx(vUv), dy = dFdy(vUv);
    vec3 E = plabToTextureSpace(vDpdu, vDpdv, vNormal, ${eye});
    vec2 uv = plabShiftedUv(${textures.map((t) => t.name + ', ').join('')}vUv, E, vec4(dx, dy));
    oColor = vec4(clientSrgb(textureGrad(uAlbedo, uv, dx, dy).rgb), 1.0);
}
`;
}

async function drawCase(renderer, name) {
    const base = `/export/${name}/`;
    const manifest = await (await fetchOk(base + 'data/manifest.json')).json();
    const functionFile = await fetch(base + 'function.frag');
    let fragmentShader;
    const plab = {};
    if (functionFile.ok) {
        fragmentShader = functionMaterialShader(await functionFile.text(), manifest);
    } else {
        const side = await (await fetchOk(base + 'shader.frag.json')).json();
        // The export's first line is its #version; three.js puts its own first (glslVersion below).
        const exported = await (await fetchOk(base + 'shader.frag')).text();
        if (!exported.startsWith('#version 300 es\n')) throw new Error(`${name}: shader.frag does not start with #version 300 es`);
        fragmentShader = exported.slice('#version 300 es\n'.length);
        for (const block of side.uniform_blocks) for (const m of block.members) plab[m.name] = uniformValue(m);
    }

    const uniforms = {};
    for (const entry of manifest.textures) {
        if (entry.target === '2d') uniforms[entry.name] = { value: await exrTexture(base + 'data/', entry) };
        else if (entry.target === '3d') uniforms[entry.name] = { value: await volumeTexture(base + 'data/', entry) };
        else throw new Error(`${name}: a ${entry.target} texture (${entry.name}) has no WebGL2 form`);
    }
    if (functionFile.ok) {
        const [ex, ey, ez] = manifest.camera.eye, [vx, vy, vz] = manifest.camera.view_to_eye;
        uniforms.uClientEye = { value: new THREE.Vector3(ex, ey, ez) };
        uniforms.uClientViewToEye = { value: new THREE.Vector3(vx, vy, vz) };
    } else {
        uniforms.plab = { value: plab };
    }
    uniforms.uClientViewProjection = { value: new THREE.Matrix4().fromArray(manifest.camera.view_projection) };

    const vertices = new Float32Array(await (await fetchOk(base + 'data/' + manifest.mesh.vertices)).arrayBuffer());
    const indices = new Uint32Array(await (await fetchOk(base + 'data/' + manifest.mesh.indices)).arrayBuffer());
    const stride = manifest.mesh.stride / 4;
    const interleaved = new THREE.InterleavedBuffer(vertices, stride);
    const geometry = new THREE.BufferGeometry();
    for (const a of manifest.mesh.attributes)
        geometry.setAttribute(a.name, new THREE.InterleavedBufferAttribute(interleaved, a.components, a.offset / 4));
    geometry.setIndex(new THREE.BufferAttribute(indices, 1));

    const material = new THREE.RawShaderMaterial({
        vertexShader, fragmentShader, uniforms, glslVersion: THREE.GLSL3,
        side: THREE.FrontSide, depthTest: true, depthWrite: true, depthFunc: THREE.LessDepth,
    });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.frustumCulled = false;
    const scene = new THREE.Scene();
    scene.add(mesh);

    const [width, height] = manifest.camera.render_size;
    const target = new THREE.WebGLRenderTarget(width, height, {
        type: THREE.UnsignedByteType, format: THREE.RGBAFormat, depthBuffer: true,
        minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, generateMipmaps: false,
    });
    const bg = manifest.camera.background;
    renderer.setRenderTarget(target);
    renderer.setClearColor(new THREE.Color(bg[0], bg[1], bg[2]), 1.0);
    renderer.clear(true, true, true);
    renderer.render(scene, new THREE.Camera());
    const gl = renderer.getContext();
    const glError = gl.getError();
    const rows = new Uint8Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, rows);
    renderer.setRenderTarget(null);
    // The program's log, when three.js found one (it logs instead of throwing).
    const info = renderer.info.programs.map((p) => p.name).join(', ');
    const top = new Uint8Array(rows.length);
    for (let y = 0; y < height; ++y) top.set(rows.subarray((height - 1 - y) * width * 4, (height - y) * width * 4), y * width * 4);
    let binary = '';
    for (let i = 0; i < top.length; i += 0x8000) binary += String.fromCharCode.apply(null, top.subarray(i, i + 0x8000));
    return { name, width, height, glError, programs: info, pixels: btoa(binary) };
}

async function main() {
    const cases = new URLSearchParams(location.search).get('cases').split(',');
    let renderer;
    try {
        const canvas = document.getElementById('view');
        if (!canvas.getContext('webgl2')) throw new Error('no WebGL2 context');
        renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    } catch (e) {
        await post({ error: `WebGL2: ${e.message}`, webgl2: false });
        return;
    }
    const errors = [];
    const log = console.error;
    console.error = (...args) => { errors.push(args.join(' ')); log(...args); };
    THREE.ColorManagement.enabled = false;
    renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    for (const name of cases) {
        try {
            errors.length = 0;
            const result = await drawCase(renderer, name);
            if (errors.length) result.consoleErrors = errors.slice(0, 5);
            await post(result);
        } catch (e) {
            await post({ name, error: String(e && e.stack || e) });
        }
    }
    await post({ done: true });
}

main();
