openapi: 3.1.0
info:
  title: rockd
  version: 0.1.0
  summary: Procedural rocks and boulders over HTTP (Söderlund 2015, "Procedural Modeling of Rocks").
  description: |
    Every rock is a pure function of its parameters. After the preset and the defaults are applied,
    the parameters that change the bytes form a canonical text whose 64-bit XXH3 hash (16 lowercase
    hex digits) is the rock's key: the cache key, the ETag and the file name. Bodies are immutable,
    so successful responses may be cached forever. Ranges are hard limits: a value outside them is
    a 400 problem+json naming the parameter, never a clamp. An unknown parameter is an error.
  license:
    name: MIT
servers:
  - url: http://127.0.0.1:8080
paths:
  /rock:
    get:
      summary: A rock mesh as GLB, glTF or OBJ.
      description: |
        The format comes from `format`, else from `Accept` (model/gltf-binary, model/gltf+json,
        model/obj; `*/*` and `model/*` mean GLB), else GLB. Text formats are gzip-encoded when
        `Accept-Encoding` allows it. Concurrent requests for the same rock generate it once.
      operationId: getRock
      parameters: &rockParams
        - $ref: '#/components/parameters/seed'
        - $ref: '#/components/parameters/preset'
        - $ref: '#/components/parameters/method'
        - $ref: '#/components/parameters/base'
        - $ref: '#/components/parameters/iterations'
        - $ref: '#/components/parameters/phase1'
        - $ref: '#/components/parameters/movement'
        - $ref: '#/components/parameters/k'
        - $ref: '#/components/parameters/smoothing'
        - $ref: '#/components/parameters/growth'
        - $ref: '#/components/parameters/squash_y'
        - $ref: '#/components/parameters/squash_z'
        - $ref: '#/components/parameters/roughness'
        - $ref: '#/components/parameters/size'
        - $ref: '#/components/parameters/format'
        - $ref: '#/components/parameters/normals'
        - $ref: '#/components/parameters/mix'
        - $ref: '#/components/parameters/material'
        - $ref: '#/components/parameters/box'
        - $ref: '#/components/parameters/unit'
        - $ref: '#/components/parameters/jitter'
        - $ref: '#/components/parameters/chips'
        - $ref: '#/components/parameters/rounds'
        - $ref: '#/components/parameters/chip_depth'
        - $ref: '#/components/parameters/chip_variation'
        - $ref: '#/components/parameters/tessellation'
        - $ref: '#/components/parameters/Accept'
        - $ref: '#/components/parameters/AcceptEncoding'
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The mesh.
          headers: &bodyHeaders
            ETag: {$ref: '#/components/headers/ETag'}
            Cache-Control: {$ref: '#/components/headers/CacheControl'}
            X-Cache: {$ref: '#/components/headers/XCache'}
            X-Rock-Key: {$ref: '#/components/headers/XRockKey'}
            Content-Disposition: {$ref: '#/components/headers/ContentDisposition'}
            Content-Length: {$ref: '#/components/headers/ContentLength'}
            Content-Encoding: {$ref: '#/components/headers/ContentEncoding'}
            Vary: {$ref: '#/components/headers/Vary'}
            Access-Control-Allow-Origin: {$ref: '#/components/headers/AccessControlAllowOrigin'}
          content:
            model/gltf-binary: {schema: {type: string, format: binary}}
            model/gltf+json: {schema: {type: object}}
            model/obj: {schema: {type: string}}
        '304': {$ref: '#/components/responses/NotModified'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '414': {$ref: '#/components/responses/UriTooLong'}
        '431': {$ref: '#/components/responses/HeadersTooLarge'}
        '503': {$ref: '#/components/responses/Overloaded'}
    head:
      summary: The headers of GET /rock, without the body.
      operationId: headRock
      parameters: *rockParams
      responses:
        '200': {description: As GET., headers: *bodyHeaders}
        '304': {$ref: '#/components/responses/NotModified'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /rock.json:
    get:
      summary: Metadata of a rock, with links to every format and its preview.
      operationId: getRockJson
      parameters:
        - $ref: '#/components/parameters/seed'
        - $ref: '#/components/parameters/preset'
        - $ref: '#/components/parameters/method'
        - $ref: '#/components/parameters/base'
        - $ref: '#/components/parameters/iterations'
        - $ref: '#/components/parameters/phase1'
        - $ref: '#/components/parameters/movement'
        - $ref: '#/components/parameters/k'
        - $ref: '#/components/parameters/smoothing'
        - $ref: '#/components/parameters/growth'
        - $ref: '#/components/parameters/squash_y'
        - $ref: '#/components/parameters/squash_z'
        - $ref: '#/components/parameters/roughness'
        - $ref: '#/components/parameters/size'
        - $ref: '#/components/parameters/format'
        - $ref: '#/components/parameters/normals'
        - $ref: '#/components/parameters/mix'
        - $ref: '#/components/parameters/material'
        - $ref: '#/components/parameters/box'
        - $ref: '#/components/parameters/unit'
        - $ref: '#/components/parameters/jitter'
        - $ref: '#/components/parameters/chips'
        - $ref: '#/components/parameters/rounds'
        - $ref: '#/components/parameters/chip_depth'
        - $ref: '#/components/parameters/chip_variation'
        - $ref: '#/components/parameters/tessellation'
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The metadata.
          headers: *bodyHeaders
          content:
            application/json:
              schema: {$ref: '#/components/schemas/RockInfo'}
        '304': {$ref: '#/components/responses/NotModified'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /rock/preview.png:
    get:
      summary: A PNG preview rendered headless (EGL, OpenGL 3.3) with the thesis shaders.
      description: |
        Takes every mesh parameter plus the view. Rendered on dedicated render threads; cached in
        its own LRU (--preview-cache-mb) under a key that extends the rock's. If the renderer is
        disabled (--no-renderer) or could not start, the answer is 503 and meshes are still served.
      operationId: getPreview
      parameters:
        - $ref: '#/components/parameters/seed'
        - $ref: '#/components/parameters/preset'
        - $ref: '#/components/parameters/method'
        - $ref: '#/components/parameters/base'
        - $ref: '#/components/parameters/iterations'
        - $ref: '#/components/parameters/phase1'
        - $ref: '#/components/parameters/movement'
        - $ref: '#/components/parameters/k'
        - $ref: '#/components/parameters/smoothing'
        - $ref: '#/components/parameters/growth'
        - $ref: '#/components/parameters/squash_y'
        - $ref: '#/components/parameters/squash_z'
        - $ref: '#/components/parameters/roughness'
        - $ref: '#/components/parameters/size'
        - $ref: '#/components/parameters/mix'
        - $ref: '#/components/parameters/box'
        - $ref: '#/components/parameters/unit'
        - $ref: '#/components/parameters/jitter'
        - $ref: '#/components/parameters/chips'
        - $ref: '#/components/parameters/rounds'
        - $ref: '#/components/parameters/chip_depth'
        - $ref: '#/components/parameters/chip_variation'
        - $ref: '#/components/parameters/tessellation'
        - $ref: '#/components/parameters/width'
        - $ref: '#/components/parameters/height'
        - $ref: '#/components/parameters/yaw'
        - $ref: '#/components/parameters/pitch'
        - $ref: '#/components/parameters/shader'
        - $ref: '#/components/parameters/grain'
        - $ref: '#/components/parameters/wire'
        - $ref: '#/components/parameters/background'
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The image.
          headers: *bodyHeaders
          content:
            image/png: {schema: {type: string, format: binary}}
        '304': {$ref: '#/components/responses/NotModified'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /:
    get:
      summary: The web gallery (a grid of previews, controls, a three.js 3D view of the GLB).
      operationId: getGallery
      responses:
        '200':
          description: HTML
          content:
            text/html: {schema: {type: string}}
  /vendor/three/{path}:
    get:
      summary: The three.js npm package, served for the gallery (no CDN).
      operationId: getThree
      parameters:
        - {name: path, in: path, required: true, schema: {type: string}}
      responses:
        '200': {description: A file of the package.}
        '404': {description: No such file, or three.js is not installed (--three-dir).}
  /healthz:
    get:
      summary: Liveness and state.
      operationId: getHealth
      responses:
        '200':
          description: '{"status":"ok", ...}'
          content:
            application/json:
              schema:
                type: object
                required: [status, version, uptime_s, cache, renderer]
                properties:
                  status: {type: string, const: ok}
                  version: {type: string}
                  generator: {type: integer, description: Generator version in every canonical key.}
                  uptime_s: {type: number}
                  cache:
                    type: object
                    properties:
                      entries: {type: integer}
                      bytes: {type: integer}
                      capacity: {type: integer}
                      hits: {type: integer}
                      misses: {type: integer}
                  generation:
                    type: object
                    properties:
                      inflight: {type: integer}
                      queued: {type: integer}
                      total: {type: integer}
                  renderer:
                    type: object
                    properties:
                      state: {type: string, enum: [ready, unavailable, disabled]}
                      reason: {type: string, description: Why it is not ready.}
                      platform: {type: string, enum: [device, surfaceless, default], description: The EGL platform used.}
                      vendor: {type: string}
                      renderer: {type: string, description: 'GL_RENDERER, e.g. llvmpipe (LLVM 15.0.6, 256 bits)'}
                      threads: {type: integer}
                      noise_ms: {type: number, description: Time to precompute the granite noise texture.}
  /metrics:
    get:
      summary: Prometheus metrics (text format 0.0.4).
      operationId: getMetrics
      responses:
        '200':
          description: rockd_requests_total, rockd_request_duration_seconds, rockd_generation_duration_seconds, rockd_generations_total, rockd_cache_*, rockd_inflight_generations, rockd_queued_generations, rockd_rejected_total.
          content:
            text/plain: {schema: {type: string}}
  /openapi.yaml:
    get:
      summary: This document.
      operationId: getOpenApi
      responses:
        '200':
          description: OpenAPI 3.1
          content:
            application/yaml: {schema: {type: string}}
components:
  parameters:
    seed:
      name: seed
      in: query
      description: Random seed; the same parameters give byte-identical output everywhere.
      schema: {type: integer, minimum: 0, maximum: 18446744073709551615, default: 0}
    preset:
      name: preset
      in: query
      description: |
        Named defaults; explicit parameters override them. boulder (icosa, edge movement, 3 steps),
        pebble (smooth oval, 2 steps), chunky (2 full + 1 half step, wide growth), lumpy (2 + 2 steps,
        strong features), gem (smooth, faceted, glossy material); with method=chip: block (few
        chips, crisp faces), slab (a flat box, chipped), eroded (several rounds of chipping).
      schema: {type: string, enum: [boulder, pebble, chunky, lumpy, gem, block, slab, eroded]}
    method:
      name: method
      in: query
      description: Sphere inflation (thesis 3.2) or segmented edges, feature edges and corner chipping (3.3). Each method's key holds only its own parameters.
      schema: {type: string, enum: [inflate, chip], default: inflate}
    base:
      name: base
      in: query
      description: Base solid of sphere inflation (3.2.1).
      schema: {type: string, enum: [tetra, octa, icosa, cube], default: icosa}
    iterations:
      name: iterations
      in: query
      description: Subdivision steps; inflation gives exactly B·4^iterations triangles (B = 4, 8, 20, 12). Requests over the server's --max-triangles are 400 naming iterations.
      schema: {type: integer, minimum: 0, maximum: 8, default: 4}
    phase1:
      name: phase1
      in: query
      description: Steps of full growth, 0 … iterations; later steps grow half as much. Defaults to iterations.
      schema: {type: integer, minimum: 0, maximum: 8}
    movement:
      name: movement
      in: query
      description: Local edge-length movement M = L·k (eq. 3) or global half-distance movement (eq. 2).
      schema: {type: string, enum: [edge, half], default: edge}
    k:
      name: k
      in: query
      description: Edge-length fraction for movement=edge (ignored, and not part of the key, under movement=half).
      schema: {type: number, minimum: 0, maximum: 1, default: 0.2}
    smoothing:
      name: smoothing
      in: query
      description: Recursive smoothing, movement × 1/step (eq. 5).
      schema: {type: boolean, default: true}
    growth:
      name: growth
      in: query
      description: '"lo,hi" within 0 … 2, lo ≤ hi: range of the random factor R on vertex movement (eq. 4).'
      schema: {type: string, pattern: '^[0-9.eE+-]+,[0-9.eE+-]+$', default: '0.5,1'}
    squash_y:
      name: squash_y
      in: query
      description: '"lo,hi" within 0.05 … 1: random y scale of the base vertices and of the movement.'
      schema: {type: string, pattern: '^[0-9.eE+-]+,[0-9.eE+-]+$', default: '0.333,0.667'}
    squash_z:
      name: squash_z
      in: query
      description: '"lo,hi" within 0.05 … 1: random z scale of the base vertices and of the movement.'
      schema: {type: string, pattern: '^[0-9.eE+-]+,[0-9.eE+-]+$', default: '0.5,1'}
    roughness:
      name: roughness
      in: query
      description: Final fractal-noise displacement (5 octaves of gradient noise, radial) as a fraction of the size (5.1.2).
      schema: {type: number, minimum: 0, maximum: 0.25, default: 0}
    size:
      name: size
      in: query
      description: Longest extent of the rock, in metres.
      schema: {type: number, minimum: 0.01, maximum: 1000, default: 1}
    format:
      name: format
      in: query
      description: Body format; without it the Accept header decides. Not part of the key.
      schema: {type: string, enum: [glb, gltf, obj], default: glb}
    normals:
      name: normals
      in: query
      description: Exported normals; flat and mix give every triangle its own vertices, mix interpolating flat and smooth by mix (3.4.2).
      schema: {type: string, enum: [smooth, flat, mix], default: smooth}
    mix:
      name: mix
      in: query
      description: Flat (0) ↔ phong (1) interpolation for normals=mix.
      schema: {type: number, minimum: 0, maximum: 1, default: 0.5}
    material:
      name: material
      in: query
      description: Exported PBR material, rough granite grey or a glossy gem.
      schema: {type: string, enum: [granite, gem], default: granite}
    width:
      name: width
      in: query
      description: Image width in pixels.
      schema: {type: integer, minimum: 16, maximum: 2048, default: 512}
    height:
      name: height
      in: query
      description: Image height in pixels.
      schema: {type: integer, minimum: 16, maximum: 2048, default: 512}
    yaw:
      name: yaw
      in: query
      description: Camera angle around the vertical axis, degrees.
      schema: {type: number, minimum: -360, maximum: 360, default: 35}
    pitch:
      name: pitch
      in: query
      description: Camera elevation, degrees.
      schema: {type: number, minimum: -90, maximum: 90, default: 20}
    shader:
      name: shader
      in: query
      description: granite (Perlin-noise 3D texture, 3.4.3), green (the thesis's modelling view), normals (as colours). The preview's flat↔phong weight is `mix`.
      schema: {type: string, enum: [granite, green, normals], default: granite}
    grain:
      name: grain
      in: query
      description: Granite texture scale (repeats across the rock).
      schema: {type: number, minimum: 0.5, maximum: 64, default: 4}
    wire:
      name: wire
      in: query
      description: Overlay the triangle edges.
      schema: {type: boolean, default: false}
    background:
      name: background
      in: query
      description: Background colour as rrggbb or rrggbbaa hex (a leading '#' is allowed), or transparent.
      schema: {type: string, default: 1e2228}
    box:
      name: box
      in: query
      description: 'method=chip: "x,y,z", relative box dimensions, each within 0.1 … 1 (the longest becomes the size).'
      schema: {type: string, pattern: '^[0-9.eE+-]+,[0-9.eE+-]+,[0-9.eE+-]+$', default: '1,0.75,0.55'}
    unit:
      name: unit
      in: query
      description: 'method=chip: S_unit, the feature-edge segment length relative to the box; every edge gets floor(L / S_unit) segments (3.3.1). Smaller means more triangles; over the server budget is a 400 naming unit.'
      schema: {type: number, minimum: 0.02, maximum: 0.5, default: 0.08}
    jitter:
      name: jitter
      in: query
      description: 'method=chip: random shift of segment points along their edge, a fraction of S_unit.'
      schema: {type: number, minimum: 0, maximum: 0.5, default: 0.2}
    chips:
      name: chips
      in: query
      description: 'method=chip: corners chipped per round (3.3.6).'
      schema: {type: integer, minimum: 0, maximum: 8, default: 3}
    rounds:
      name: rounds
      in: query
      description: 'method=chip: rounds of chipping; round 1 picks among the box corners, each later round among the corners the last one made.'
      schema: {type: integer, minimum: 0, maximum: 6, default: 1}
    chip_depth:
      name: chip_depth
      in: query
      description: 'method=chip: fraction of each of a corner''s three feature edges cut away.'
      schema: {type: number, minimum: 0.05, maximum: 0.45, default: 0.25}
    chip_variation:
      name: chip_variation
      in: query
      description: 'method=chip: random relative variation of chip_depth per edge.'
      schema: {type: number, minimum: 0, maximum: 0.9, default: 0.3}
    tessellation:
      name: tessellation
      in: query
      description: 'method=chip: face tessellation: delaunay (refined constrained Delaunay, no angle under 15° in the tested space), subdivide (recursive subdivision of segmented edges, 3.3.4), earclip (3.3.2) or sharpest (3.3.3).'
      schema: {type: string, enum: [delaunay, subdivide, earclip, sharpest], default: delaunay}
    Accept:
      name: Accept
      in: header
      description: Chooses the format when `format` is absent.
      schema: {type: string}
    AcceptEncoding:
      name: Accept-Encoding
      in: header
      description: gzip is used for gltf and obj bodies when allowed.
      schema: {type: string}
    IfNoneMatch:
      name: If-None-Match
      in: header
      description: An ETag from an earlier response; a match answers 304 without generating anything.
      schema: {type: string}
  headers:
    ETag:
      description: '"<key>.<ext>", with ".gz" appended for a gzip body.'
      schema: {type: string}
    CacheControl:
      description: public, max-age=31536000, immutable
      schema: {type: string}
    XCache:
      description: HIT when the body came from the cache, MISS when it was generated (or waited for) now.
      schema: {type: string, enum: [HIT, MISS]}
    XRockKey:
      description: The rock's key, 16 lowercase hex digits.
      schema: {type: string, pattern: '^[0-9a-f]{16}$'}
    ContentDisposition:
      description: inline; filename="rock-<key>.<ext>"
      schema: {type: string}
    ContentLength:
      description: Always set; bodies are complete before they are sent.
      schema: {type: integer}
    ContentEncoding:
      description: gzip, for gltf and obj when Accept-Encoding allows it.
      schema: {type: string}
    Vary:
      description: Accept, Accept-Encoding
      schema: {type: string}
    AccessControlAllowOrigin:
      description: '*'
      schema: {type: string}
    RetryAfter:
      description: Seconds to wait before retrying.
      schema: {type: integer}
  responses:
    NotModified:
      description: If-None-Match matched; no body.
    BadRequest:
      description: A parameter is unknown, repeated, malformed or out of range (param names it), a request body was sent, or the rock is over the server's triangle budget (param = iterations).
      content:
        application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}
    NotAcceptable:
      description: Accept names no format rockd makes and no format parameter was given.
      content:
        application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}
    UriTooLong:
      description: The request target is longer than 8 KiB.
      content:
        application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}
    HeadersTooLarge:
      description: A header line is longer than 8 KiB.
      content:
        application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}
    Overloaded:
      description: Every generation slot is busy and the queue is full, the render queue is full or its deadline passed, the renderer is unavailable or disabled, or rockd is shutting down; cached rocks are still served.
      headers:
        Retry-After: {$ref: '#/components/headers/RetryAfter'}
      content:
        application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}
  schemas:
    Problem:
      type: object
      description: RFC 9457 problem details. Unknown routes are 404, other methods 405 (with Allow).
      required: [type, title, status, detail]
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        param: {type: string, description: The offending parameter, where there is one.}
    RockInfo:
      type: object
      required: [key, params, vertices, triangles, bbox, area, volume, links]
      properties:
        key: {type: string}
        canonical: {type: string, description: The canonical parameter text the key hashes.}
        params: {type: object, description: The canonical parameters after presets and defaults.}
        vertices: {type: integer}
        triangles: {type: integer}
        bbox:
          type: object
          properties:
            min: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
            max: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
        area: {type: number, description: Surface area in m².}
        volume: {type: number, description: Enclosed volume in m³.}
        links:
          type: object
          properties:
            glb: {type: string, format: uri}
            gltf: {type: string, format: uri}
            obj: {type: string, format: uri}
            preview: {type: string, format: uri}
