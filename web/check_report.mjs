// Opens a bifctl HTML report in headless Chromium, offline, waits until
// every plot is drawn, and prints one JSON object: the console errors, page
// errors, dialogs and network requests seen, and per plot div its number of
// traces and of drawn trace elements. Saves a full-page screenshot.
//
//   node web/check_report.mjs REPORT.html SCREENSHOT.png [PLOT_DIR]
//
// With PLOT_DIR, also one PNG per plot (PLOT_DIR/ID.png).
//
// The browser is Debian's chromium (CHROMIUM overrides /usr/bin/chromium);
// playwright-core drives it and downloads nothing.
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
import { mkdirSync } from 'node:fs';

const [report, screenshot, plotDir] = process.argv.slice(2);
if (!report || !screenshot) {
  console.error('usage: node check_report.mjs REPORT.html SCREENSHOT.png');
  process.exit(2);
}

if (plotDir) mkdirSync(plotDir, { recursive: true });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // Root in a container has no user namespace for the sandbox.
  args: ['--no-sandbox', '--disable-gpu'],
});
const result = { console_errors: [], page_errors: [], dialogs: [], requests: [] };
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, offline: true });
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') result.console_errors.push(m.text());
  });
  page.on('pageerror', (e) => result.page_errors.push(String(e)));
  page.on('dialog', async (d) => {
    result.dialogs.push(`${d.type()}: ${d.message()}`);
    await d.dismiss();
  });
  page.on('request', (r) => {
    const url = r.url();
    if (!url.startsWith('file:') && !url.startsWith('data:') && !url.startsWith('blob:'))
      result.requests.push(url);
  });
  await page.goto(pathToFileURL(report).href, { waitUntil: 'load' });
  await page.waitForFunction(
    () => document.documentElement.hasAttribute('data-bifctl-rendered'), null, { timeout: 60000 });
  Object.assign(result, await page.evaluate(() => {
    const plots = {};
    for (const div of document.querySelectorAll('div.plot')) {
      plots[div.id] = {
        traces: Array.isArray(div.data) ? div.data.length : -1,
        // Drawn traces: scatter and heatmap layers in the plot's SVG.
        drawn: div.querySelectorAll('g.trace, g.hm').length,
        x_title: div.layout?.xaxis?.title?.text ?? '',
        y_title: div.layout?.yaxis?.title?.text ?? '',
      };
    }
    return {
      rendered: document.documentElement.getAttribute('data-bifctl-rendered'),
      render_ms: Number(document.documentElement.getAttribute('data-bifctl-render-ms')),
      title: document.title,
      heading: document.getElementById('report-title')?.textContent ?? '',
      body_text: document.body.innerText,
      script_elements: document.querySelectorAll('script').length,
      plots,
    };
  }));
  await page.screenshot({ path: screenshot, fullPage: true });
  if (plotDir) {
    for (const id of Object.keys(result.plots))
      await page.locator(`[id="${id}"]`).screenshot({ path: `${plotDir}/${id}.png` });
  }
} finally {
  await browser.close();
}
process.stdout.write(JSON.stringify(result) + '\n');
