// node check-no-script.js DIR: opens every .svg and .html file in DIR (the outputs
// tests/scheme/test-markup.scm wrote from hostile text) from disk in headless Chromium
// (Debian's /usr/bin/chromium, or $CHROMIUM), driven by playwright-core, and checks that none
// of the injected scripts ran: no dialog opened, window.__pwned is unset after the page has
// loaded (and after a moment more, for handlers), and no page error. Each file must also show
// the hostile text as text (its textContent holds "window.__pwned"), so that an output that
// dropped the payload does not pass as an escaped one. Prints one line per file; exits 1 on a
// failure. Issue 35, item 16; docs/reliability.md, "Injection".
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const [dir] = process.argv.slice(2);
if (!dir) {
  console.error('usage: node check-no-script.js DIR');
  process.exit(2);
}

(async () => {
  const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath)) {
    console.log(`FAIL: ${executablePath} not found (tools/install-deps installs Debian's chromium)`);
    process.exit(1);
  }
  const files = fs.readdirSync(dir).filter((f) => /\.(svg|html)$/.test(f)).sort();
  if (files.length < 3) {
    console.log(`FAIL: ${dir} holds ${files.length} .svg/.html files; test-markup.scm writes at least 3`);
    process.exit(1);
  }
  const userDir = fs.mkdtempSync(path.join(os.tmpdir(), 'evomotion-chromium-'));
  let context;
  let failures = 0;
  try {
    context = await chromium.launchPersistentContext(userDir, {
      executablePath,
      headless: true,
      args: ['--no-sandbox', '--disable-background-networking', '--no-first-run'],
    });
    for (const f of files) {
      const page = await context.newPage();
      const problems = [];
      page.on('dialog', async (d) => {
        problems.push(`a ${d.type()} dialog opened: ${d.message()}`);
        await d.dismiss();
      });
      page.on('pageerror', (e) => problems.push('page error: ' + e.message));
      await page.goto('file://' + path.resolve(dir, f), { waitUntil: 'load' });
      await page.waitForTimeout(300);
      const seen = await page.evaluate(() => ({
        pwned: window.__pwned === undefined ? null : String(window.__pwned),
        text: document.documentElement ? document.documentElement.textContent : '',
        root: document.documentElement ? document.documentElement.nodeName : '',
      }));
      if (seen.pwned !== null) problems.push(`an injected script ran (window.__pwned = ${seen.pwned})`);
      if (!seen.text.includes('window.__pwned')) problems.push('the hostile text is not shown as text');
      if (!/^(svg|html)$/i.test(seen.root)) problems.push(`the document's root is ${seen.root} (not well-formed?)`);
      if (problems.length) {
        failures++;
        console.log(`FAIL: ${f}: ${problems.join('; ')}`);
      } else {
        console.log(`ok: ${f}: no script ran, the hostile text shown as text`);
      }
      await page.close();
    }
  } finally {
    if (context) await context.close();
    fs.rmSync(userDir, { recursive: true, force: true });
  }
  process.exit(failures ? 1 : 0);
})().catch((e) => {
  console.log('FAIL: ' + e.message);
  process.exit(1);
});
