import { defineConfig } from '@playwright/test';

// Debian's Chromium (installed by scripts/setup.mjs): `npx playwright install` cannot
// download browsers on these machines. No GPU here; WebGL would run on SwiftShader.
export default defineConfig({
  testDir: 'tests/e2e',
  timeout: 60_000,
  reporter: [['list']],
  use: {
    baseURL: 'http://127.0.0.1:5173',
    launchOptions: {
      executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
      args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    },
  },
  webServer: [
    {
      command: 'npx vite --host 127.0.0.1 --port 5173 --strictPort',
      url: 'http://127.0.0.1:5173',
      reuseExistingServer: !process.env.CI,
      timeout: 60_000,
    },
    {
      // The production build (app, example page, both widget builds) under the strict CSP.
      command: 'npm run build:web --silent && npx vite preview --port 4174 --strictPort',
      url: 'http://127.0.0.1:4174/embed.html',
      reuseExistingServer: !process.env.CI,
      timeout: 180_000,
    },
  ],
});
