// Parallax Lab's real-client test, the Node side (tests/web/README.md): serves client.html,
// client.mjs, three.js (the pinned copy under --modules) and the exported cases (--root, one
// folder per case: shader.frag, shader.frag.json, data/), starts headless Chromium on the page,
// and writes what the page posts: OUT/NAME.rgba (RGBA8, row 0 at the top) and OUT/NAME.json.
// Stops Chromium and itself when every case has reported, or after --timeout seconds.
//   node run.mjs --modules DIR --root DIR --cases a,b,c --out DIR [--chromium PATH] [--timeout S]
// Exit: 0 every case drawn; 77 Chromium could not start at all (the caller skips); 1 anything
// else, one line on stderr per problem (no WebGL2, a shader three.js could not compile, a timeout).
import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync, existsSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['modules', 'root', 'cases', 'out'])
    if (!args[k]) { console.error(`run.mjs: --${k} is required`); process.exit(2); }
for (const k of ['modules', 'root', 'out']) args[k] = resolve(args[k]);  // relative paths: from the caller's folder
const cases = args.cases.split(',');
const timeoutS = Number(args.timeout || 180);
const chromium = args.chromium || 'chromium';
mkdirSync(args.out, { recursive: true });

const types = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript', '.json': 'application/json' };
// A path under `base`, or null when the request would leave it.
function under(base, rest) {
    const p = normalize(join(base, decodeURIComponent(rest)));
    return p.startsWith(resolve(base)) ? p : null;
}
const results = new Map();
const problems = [];
let requests = 0;
let finish;
const finished = new Promise((r) => { finish = r; });

const server = createServer((req, res) => {
    ++requests;
    const url = new URL(req.url, 'http://x');
    if (req.method === 'POST' && url.pathname === '/result') {
        let body = '';
        req.on('data', (d) => { body += d; });
        req.on('end', () => {
            res.end('ok');
            const r = JSON.parse(body);
            if (r.done) return finish();
            if (r.error) {
                problems.push(`${r.name || 'page'}: ${r.error.split('\n')[0]}`);
                if (r.webgl2 === false || !r.name) return finish();
                results.set(r.name, null);
            } else {
                writeFileSync(join(args.out, `${r.name}.rgba`), Buffer.from(r.pixels, 'base64'));
                writeFileSync(join(args.out, `${r.name}.json`),
                    JSON.stringify({ width: r.width, height: r.height, glError: r.glError, consoleErrors: r.consoleErrors || [] }));
                if (r.glError) problems.push(`${r.name}: WebGL error ${r.glError}`);
                for (const e of r.consoleErrors || []) problems.push(`${r.name}: ${e.split('\n')[0]}`);
                results.set(r.name, r);
            }
            if (cases.every((c) => results.has(c))) finish();
        });
        return;
    }
    let file = null;
    if (url.pathname === '/client.html' || url.pathname === '/client.mjs') file = join(here, url.pathname);
    else if (url.pathname.startsWith('/three/')) file = under(join(args.modules, 'three'), url.pathname.slice(7));
    else if (url.pathname.startsWith('/export/')) file = under(args.root, url.pathname.slice(8));
    if (!file || !existsSync(file) || !statSync(file).isFile()) { res.statusCode = 404; return res.end(); }
    res.setHeader('content-type', types[extname(file)] || 'application/octet-stream');
    res.end(readFileSync(file));
});

server.listen(0, '127.0.0.1', () => {
    const port = server.address().port;
    const profile = mkdtempSync(join(tmpdir(), 'plab-chromium-'));
    const page = `http://127.0.0.1:${port}/client.html?cases=${cases.join(',')}`;
    // Software WebGL2 through SwiftShader (recent Chromium needs --enable-unsafe-swiftshader for it).
    const child = spawn(chromium, ['--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
        '--ignore-gpu-blocklist', '--no-first-run', '--no-default-browser-check', '--disable-extensions',
        `--user-data-dir=${profile}`, page], { stdio: ['ignore', 'ignore', 'pipe'] });
    let stderr = '';
    child.stderr.on('data', (d) => { stderr += d; });
    let startFailed = null;
    let timedOut = false;  // then Chromium started (it is killed here): a failure, not a skip
    child.on('error', (e) => { startFailed = e.message; finish(); });
    child.on('exit', (code) => {
        if (requests === 0 && !timedOut) startFailed = `exited with ${code} before loading the page`;
        finish();
    });
    const timer = setTimeout(() => {
        timedOut = true;
        problems.push(`timed out after ${timeoutS} s (${results.size} of ${cases.length} cases reported)`);
        finish();
    }, timeoutS * 1000);
    finished.then(async () => {
        clearTimeout(timer);
        if (child.exitCode === null && !startFailed) {
            const exited = new Promise((r) => child.once('exit', r));
            child.kill('SIGKILL');
            await exited;
        }
        server.close();
        try { rmSync(profile, { recursive: true, force: true, maxRetries: 5 }); } catch { /* a profile left in tmp */ }
        if (startFailed) {
            const last = stderr.trim().split('\n').filter((l) => !/dbus|Fontconfig/.test(l)).pop() || '';
            console.error(`run.mjs: Chromium (${chromium}) could not start: ${startFailed} ${last}`.trim());
            process.exit(77);
        }
        for (const c of cases) if (!results.has(c) && !problems.some((p) => p.startsWith('timed out'))) problems.push(`${c}: no result`);
        for (const p of problems) console.error(`run.mjs: ${p}`);
        process.exit(problems.length ? 1 : 0);
    });
});
