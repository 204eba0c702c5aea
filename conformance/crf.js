// A second-language reference client for `ltf conform`: textbook RLS / CRF in plain JavaScript.
//
//   ltf conform vectors --algorithm crf --count 30 --seed 11 --out vectors
//   node conformance/crf.js vectors traces
//   ltf conform check traces/*.json --vectors vectors
//
// The recursion is (4.2)-(4.3) as the thesis prints them (the "conventional" formulation):
// P_{k+1} = (P_k - P_k phi^T (lam I + phi P_k phi^T)^-1 phi P_k) / lam, then
// theta_{k+1} = theta_k + P_{k+1} phi^T (y_k - phi theta_k), with S solved by Gaussian elimination.
// Numbers are read with parseFloat (correctly rounded) and written with plain JSON.stringify,
// which writes NaN and Infinity as null: the checker reads null as a non-finite state.
"use strict";
const fs = require("fs");
const path = require("path");

const mat = (r, c) => Array.from({ length: r }, () => new Array(c).fill(0));
const mul = (A, B) => {
  const C = mat(A.length, B[0].length);
  for (let i = 0; i < A.length; i++)
    for (let k = 0; k < B.length; k++)
      for (let j = 0; j < B[0].length; j++) C[i][j] += A[i][k] * B[k][j];
  return C;
};
const tr = (A) => A[0].map((_, j) => A.map((row) => row[j]));

// solve S X = B by Gaussian elimination with partial pivoting
function solve(S, B) {
  const n = S.length, A = S.map((r, i) => r.concat(B[i]));
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(A[r][c]) > Math.abs(A[p][c])) p = r;
    [A[c], A[p]] = [A[p], A[c]];
    for (let r = c + 1; r < n; r++) {
      const f = A[r][c] / A[c][c];
      for (let j = c; j < A[0].length; j++) A[r][j] -= f * A[c][j];
    }
  }
  const X = mat(n, B[0].length);
  for (let r = n - 1; r >= 0; r--)
    for (let j = 0; j < X[0].length; j++) {
      let s = A[r][n + j];
      for (let k = r + 1; k < n; k++) s -= A[r][k] * X[k][j];
      X[r][j] = s / A[r][r];
    }
  return X;
}

function run(c) {
  const num = (a) => (Array.isArray(a) ? a.map(num) : parseFloat(a));
  const inp = c.inputs;
  const lam = c.algorithm === "rls" ? 1 : num(inp.params.lam);
  let theta = num(inp.theta0).map((x) => [x]);
  let P = num(inp.P0);
  const phis = num(inp.phis), ys = num(inp.ys);
  const thetas = [theta.map((r) => r[0])], Ps = [P];
  for (let k = 0; k < phis.length; k++) {
    const phi = phis[k], y = ys[k].map((x) => [x]);
    const PphiT = mul(P, tr(phi));
    const S = mul(phi, PphiT).map((r, i) => r.map((x, j) => x + (i === j ? lam : 0)));
    const corr = mul(PphiT, solve(S, mul(phi, P)));
    P = P.map((r, i) => r.map((x, j) => (x - corr[i][j]) / lam));
    const e = y.map((r, i) => [r[0] - mul([phi[i]], theta)[0][0]]);
    const dth = mul(mul(P, tr(phi)), e);
    theta = theta.map((r, i) => [r[0] + dth[i][0]]);
    thetas.push(theta.map((r) => r[0]));
    Ps.push(P);
  }
  return { theta: thetas, P: Ps };
}

const [vectors, out] = process.argv.slice(2);
if (!vectors || !out) {
  console.error("usage: node crf.js VECTOR_DIR TRACE_DIR");
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });
for (const f of fs.readdirSync(vectors).filter((f) => f.endsWith(".json") && f !== "index.json").sort()) {
  const c = JSON.parse(fs.readFileSync(path.join(vectors, f), "utf8"));
  const head = { schema: "ltf-trace/1", case: c.id, implementation: "conformance/crf.js (textbook (4.2)-(4.3))" };
  let body;
  if (c.algorithm !== "crf" && c.algorithm !== "rls") body = { unsupported: `algorithm ${c.algorithm}` };
  else body = { precision: "binary64", ...run(c) };
  fs.writeFileSync(path.join(out, f), JSON.stringify({ ...head, ...body }));
}
