use wgpu::util::DeviceExt;

use crate::error::Result;
use crate::gpu::{read_texture_rgba8, GpuContext, PendingRead};
use crate::render::camera::RenderParams;
use crate::scene::Scene;

use crate::render::pipelines::{
    face_pipeline, sphere_pipeline, DepthUse, FaceVertex, ImpostorVertex, COLOR_FORMAT,
    DEPTH_FORMAT, IMPOSTOR_VERTICES, MASKED_DEPTH_FORMAT,
};

/// Draws the particle buffer, the scene's obstacles as boxes and its solids as their meshes,
/// into an off-screen texture and reads it back as RGBA8 rows.
pub struct Renderer {
    pipeline: wgpu::RenderPipeline,
    /// The obstacles' faces and the tank's (floor and far walls, when drawn), with their
    /// pipeline; None when there are none.
    obstacles: Option<(wgpu::RenderPipeline, wgpu::Buffer, u32)>,
    /// The obstacles, when the scene lifts one: their faces are rewritten for each frame's
    /// time (they lead the faces' buffer).
    lifted: Option<crate::scene::ObstacleMotion>,
    /// The solids, when one moves, and where their faces start in the faces' buffer (after
    /// the obstacles' and the tank's): rewritten for each frame's time.
    moving_solids: Option<(Vec<crate::scene::solid::Solid>, u64)>,
    /// The see-through solids' pipeline and their vertices, at the faces' buffer's end.
    see_through: Option<(wgpu::RenderPipeline, u32)>,
    /// Where the camera stands at the start: which of a container's walls are drawn.
    eye: glam::Vec3,
    bind_group: wgpu::BindGroup,
    /// The camera and what its uniform is made from, for cameras that move.
    uniform: wgpu::Buffer,
    camera: crate::scene::Camera,
    settings: crate::scene::RenderSettings,
    spacing: f32,
    colour: wgpu::Texture,
    depth_view: wgpu::TextureView,
    /// The surface style's targets and passes, when the scene asks for it.
    surface: Option<crate::render::surface::SurfacePasses>,
    background: wgpu::Color,
    pub width: u32,
    pub height: u32,
}

impl Renderer {
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Self {
        let device = &ctx.device;
        let (width, height) = (scene.camera.width, scene.camera.height);
        let params = RenderParams::new(&scene.camera, &scene.render, scene.spacing);
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("render params"),
            contents: bytemuck::bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("impostor"),
            source: wgpu::ShaderSource::Wgsl(crate::sim::passes::shaders::impostor().into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("impostor"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("impostor"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        let pipeline = sphere_pipeline(
            device,
            &module,
            &[&layout],
            "impostor",
            ImpostorVertex::Coloured,
            "fs_main",
            COLOR_FORMAT,
            None,
            DepthUse::Tested(DEPTH_FORMAT),
        );
        let surface_style = scene.render.style == crate::scene::RenderStyle::Surface;
        let depth_format = match surface_style {
            true => MASKED_DEPTH_FORMAT,
            false => DEPTH_FORMAT,
        };
        let lifted = scene.obstacle_motion();
        let eye = scene.camera.position;
        let (obstacles, see_through, moving_solids) =
            faces_and_pipelines(device, &module, &layout, scene, depth_format);
        let (colour, depth) = frame_targets(device, width, height, depth_format);
        let surface = surface_style.then(|| {
            crate::render::surface::SurfacePasses::new(
                device,
                &layout,
                (width, height),
                scene.render.tint,
            )
        });
        let bg = scene.render.background;
        Self {
            pipeline,
            obstacles,
            lifted,
            moving_solids,
            see_through,
            eye,
            bind_group,
            uniform,
            camera: scene.camera.clone(),
            settings: scene.render.clone(),
            spacing: scene.spacing,
            colour,
            depth_view: depth.create_view(&Default::default()),
            surface,
            background: wgpu::Color {
                r: bg.x as f64,
                g: bg.y as f64,
                b: bg.z as f64,
                a: 1.0,
            },
            width,
            height,
        }
    }

    /// Renders the frame at `time` seconds: as `render`, from where a moving camera is then,
    /// with the colour bar if the scene asks for one.
    pub fn render_at(
        &self,
        ctx: &GpuContext,
        particles: &wgpu::Buffer,
        count: u32,
        time: f32,
    ) -> Result<Vec<u8>> {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let read = self.record_at(ctx, &mut encoder, particles, count, time);
        ctx.queue.submit([encoder.finish()]);
        let mut rgba = read.wait(&ctx.device)?;
        self.overlay(&mut rgba)?;
        Ok(rgba)
    }

    /// Records the frame at simulated time `time` and its copy to the host into `encoder`;
    /// the frame is ready once the copy is waited for and `overlay` has drawn on it.
    pub fn record_at(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        particles: &wgpu::Buffer,
        count: u32,
        time: f32,
    ) -> PendingRead {
        if self.camera.moves() {
            // Staged now, applied before the encoder's work when it is submitted.
            let params = RenderParams::new(&self.camera.at(time), &self.settings, self.spacing);
            ctx.queue
                .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&params));
        }
        if let (Some(motion), Some((_, faces, _))) = (&self.lifted, &self.obstacles) {
            let faces_now = obstacle_faces(&motion.at(time));
            ctx.queue
                .write_buffer(faces, 0, bytemuck::cast_slice(&faces_now));
        }
        if let (Some((solids, offset)), Some((_, faces, _))) =
            (&self.moving_solids, &self.obstacles)
        {
            let faces_now = crate::render::solid_faces::solid_faces(solids, time as f64, self.eye);
            ctx.queue
                .write_buffer(faces, *offset, bytemuck::cast_slice(&faces_now));
        }
        self.record(encoder, particles, count);
        PendingRead::texture(&ctx.device, encoder, &self.colour)
    }

    /// What is drawn on the read-back frame on the host: the colour bar, when asked for.
    pub fn overlay(&self, rgba: &mut [u8]) -> Result<()> {
        if self.settings.colour_bar {
            crate::render::colour_bar::draw(rgba, self.width, self.height, &self.settings)?;
        }
        Ok(())
    }

    /// The surface style's passes, when the scene renders a surface.
    pub fn surface_passes(&self) -> Option<&crate::render::surface::SurfacePasses> {
        self.surface.as_ref()
    }

    /// Renders `count` particles from `particles` and returns the frame as tight RGBA8 rows.
    pub fn render(
        &self,
        ctx: &GpuContext,
        particles: &wgpu::Buffer,
        count: u32,
    ) -> Result<Vec<u8>> {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.record(&mut encoder, particles, count);
        ctx.queue.submit([encoder.finish()]);
        read_texture_rgba8(&ctx.device, &ctx.queue, &self.colour)
    }

    /// Records the render passes of `count` particles into the colour target.
    fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: &wgpu::Buffer, count: u32) {
        let view = self.colour.create_view(&Default::default());
        // The surface style draws the scene behind the fluid into its own target first.
        let scene_target = self.surface.as_ref().map_or(&view, |s| &s.scene);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("impostor"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: scene_target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(self.background),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: if self.surface.is_some() || self.see_through.is_some() {
                            wgpu::StoreOp::Store
                        } else {
                            wgpu::StoreOp::Discard
                        },
                    }),
                    // The surface style's stencil: no fluid anywhere yet.
                    stencil_ops: self.surface.is_some().then_some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0),
                        store: wgpu::StoreOp::Store,
                    }),
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            if let Some((pipeline, faces, vertices)) = &self.obstacles {
                let clear = self.see_through.as_ref().map_or(0, |s| s.1);
                pass.set_pipeline(pipeline);
                pass.set_vertex_buffer(0, faces.slice(..));
                pass.draw(0..*vertices - clear, 0..1);
            }
            if self.surface.is_none() {
                pass.set_pipeline(&self.pipeline);
                pass.set_vertex_buffer(0, particles.slice(..));
                pass.draw(0..IMPOSTOR_VERTICES, 0..count);
            }
        }
        if let Some(surface) = &self.surface {
            surface.record(
                encoder,
                &self.bind_group,
                &self.depth_view,
                particles,
                count,
                &self.colour,
            );
        }
        if let (Some((pipeline, clear)), Some((_, faces, vertices))) =
            (&self.see_through, &self.obstacles)
        {
            self.record_see_through(
                encoder,
                &view,
                pipeline,
                faces,
                *vertices - clear..*vertices,
            );
        }
    }

    /// The see-through solids over the finished frame, tested against its depth.
    fn record_see_through(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        pipeline: &wgpu::RenderPipeline,
        faces: &wgpu::Buffer,
        range: std::ops::Range<u32>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("see-through solids"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: self.surface.is_some().then_some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Discard,
                }),
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, faces.slice(..));
        pass.draw(range, 0..1);
    }
}

/// A quad as two triangles, its corners in order around it.
fn quad(corners: [glam::Vec3; 4], normal: glam::Vec3, checker: f32) -> [FaceVertex; 6] {
    [0, 1, 2, 0, 2, 3].map(|k| {
        let p = corners[k];
        [p.x, p.y, p.z, normal.x, normal.y, normal.z, checker, 1.0]
    })
}

/// The tank around the fluid: the floor, and each wall the camera looks at from inside (a
/// wall between the camera and the fluid is left out, so it hides nothing); no walls along
/// periodic axes.
fn tank_faces(scene: &Scene) -> Vec<FaceVertex> {
    use glam::Vec3;
    let (lo, hi) = (scene.domain.min, scene.domain.max);
    let size = hi - lo;
    let checker = size.x.max(size.z) / 12.0;
    let eye = scene.camera.position;
    let corner = |x: bool, y: bool, z: bool| {
        Vec3::new(
            if x { hi.x } else { lo.x },
            if y { hi.y } else { lo.y },
            if z { hi.z } else { lo.z },
        )
    };
    let mut faces = Vec::new();
    if !scene.periodic[1] {
        faces.extend(quad(
            [
                corner(false, false, false),
                corner(true, false, false),
                corner(true, false, true),
                corner(false, false, true),
            ],
            Vec3::Y,
            checker,
        ));
    }
    for axis in [0usize, 2] {
        if scene.periodic[axis] {
            continue;
        }
        let other = 2 - axis;
        for high in [false, true] {
            let seen_from_inside = if high {
                eye[axis] < hi[axis]
            } else {
                eye[axis] > lo[axis]
            };
            if !seen_from_inside {
                continue;
            }
            let at = |along: bool, up: bool| {
                let mut flags = [false; 3];
                flags[axis] = high;
                flags[other] = along;
                flags[1] = up;
                corner(flags[0], flags[1], flags[2])
            };
            let mut normal = Vec3::ZERO;
            normal[axis] = if high { -1.0 } else { 1.0 };
            faces.extend(quad(
                [
                    at(false, false),
                    at(true, false),
                    at(true, true),
                    at(false, true),
                ],
                normal,
                checker,
            ));
        }
    }
    faces
}

/// The faces drawn with the scene (the obstacles', the tank's and the solids'), their buffer and
/// pipeline; the see-through solids' pipeline and vertex count; and the solids when one moves,
/// with where their faces start in the buffer.
#[allow(clippy::type_complexity)]
fn faces_and_pipelines(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::BindGroupLayout,
    scene: &Scene,
    depth_format: wgpu::TextureFormat,
) -> (
    Option<(wgpu::RenderPipeline, wgpu::Buffer, u32)>,
    Option<(wgpu::RenderPipeline, u32)>,
    Option<(Vec<crate::scene::solid::Solid>, u64)>,
) {
    let (vertices, solids_offset) = scene_faces(scene);
    let moving_solids = scene
        .has_moving_solids()
        .then(|| (scene.solids.clone(), solids_offset));
    let clear = crate::render::solid_faces::see_through_vertices(&vertices);
    let see_through = (clear > 0).then(|| {
        // Both sides of every face, blended over what is drawn, depth-tested against it and
        // not written, so a face behind another still shows through.
        let pipeline = face_pipeline(
            device,
            module,
            layout,
            ("see-through solids", ("vs_see_through", "fs_see_through")),
            Some(wgpu::BlendState::ALPHA_BLENDING),
            DepthUse::TestedUnwritten(depth_format),
        );
        (pipeline, clear)
    });
    let obstacles = (!vertices.is_empty()).then(|| {
        // Opaque lit faces, none culled: the winding differs by face.
        let pipeline = face_pipeline(
            device,
            module,
            layout,
            ("obstacles", ("vs_box", "fs_box")),
            None,
            DepthUse::Tested(depth_format),
        );
        (
            pipeline,
            face_buffer(device, &vertices),
            vertices.len() as u32,
        )
    });
    (obstacles, see_through, moving_solids)
}

/// The faces' vertex buffer, rewritten where obstacles or solids move.
fn face_buffer(device: &wgpu::Device, vertices: &[FaceVertex]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("obstacle faces"),
        contents: bytemuck::cast_slice(vertices),
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
    })
}

/// The lit faces drawn behind and among the particles at the start: the obstacles', the
/// tank's (when drawn) and the solids', and the byte offset where the solids' begin.
fn scene_faces(scene: &Scene) -> (Vec<FaceVertex>, u64) {
    let mut vertices = obstacle_faces(&scene.obstacles);
    if scene.render.tank {
        vertices.extend(tank_faces(scene));
    }
    let solids_offset = (vertices.len() * std::mem::size_of::<FaceVertex>()) as u64;
    vertices.extend(crate::render::solid_faces::solid_faces(
        &scene.solids,
        0.0,
        scene.camera.position,
    ));
    (vertices, solids_offset)
}

/// Every face of every box as two triangles, each vertex its position, the face's normal and
/// no checker.
fn obstacle_faces(boxes: &[crate::scene::Aabb]) -> Vec<FaceVertex> {
    let mut vertices = Vec::with_capacity(boxes.len() * 36);
    for b in boxes {
        let corner = |c: [usize; 3]| {
            glam::Vec3::new(
                if c[0] == 0 { b.min.x } else { b.max.x },
                if c[1] == 0 { b.min.y } else { b.max.y },
                if c[2] == 0 { b.min.z } else { b.max.z },
            )
        };
        for axis in 0..3 {
            for side in 0..2 {
                let mut normal = glam::Vec3::ZERO;
                normal[axis] = if side == 0 { -1.0 } else { 1.0 };
                // The face's four corners, in order around it.
                let corners = [(0, 0), (1, 0), (1, 1), (0, 1)].map(|(u, v)| {
                    let mut c = [0usize; 3];
                    c[axis] = side;
                    c[(axis + 1) % 3] = u;
                    c[(axis + 2) % 3] = v;
                    corner(c)
                });
                vertices.extend(quad(corners, normal, 0.0));
            }
        }
    }
    vertices
}

/// The colour target (copied out) and its depth buffer.
fn frame_targets(
    device: &wgpu::Device,
    width: u32,
    height: u32,
    depth_format: wgpu::TextureFormat,
) -> (wgpu::Texture, wgpu::Texture) {
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let colour = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("frame"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        // The surface style copies the scene behind the fluid in before shading the fluid.
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let depth = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("depth"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: depth_format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    (colour, depth)
}
